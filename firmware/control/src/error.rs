//! What the control step refuses, and why.

use cam_estimator::EstimateError;
use core::fmt;

/// A policy whose arrays do not fit together (caught when the firmware builds its [`crate::Actor`]s).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ActorError {
    /// Fewer than 1 or more than [`crate::MAX_LAYERS`] linear layers.
    LayerCount { layers: usize },
    /// A layer width of 0 or beyond [`crate::MAX_WIDTH`].
    Width { width: usize },
    /// The flat parameter array does not have the sizes' length.
    ParameterCount { expected: usize, got: usize },
    /// The normaliser arrays do not have the input width.
    NormaliserLength { expected: usize, got: usize },
    /// An observation of the wrong length.
    InputLength { expected: usize, got: usize },
    /// An action buffer of the wrong length.
    OutputLength { expected: usize, got: usize },
    /// An actor whose input or output width is not its agent's (`agent`: "leg" or "arm").
    Shape { agent: &'static str, inputs: usize, outputs: usize, expected_inputs: usize, expected_outputs: usize },
}

/// Why a control step gave no targets.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ControlError {
    /// The CAM estimator refused the sensor values (non-finite, quaternion not unit, joint angle out of
    /// range, overflow).
    Estimate(EstimateError),
    /// A non-finite base velocity or height.
    NonFiniteSensor,
    /// The policy's arrays are inconsistent.
    Actor(ActorError),
    /// An observation buffer of the wrong length.
    ObservationLength { expected: usize, got: usize },
    /// The actors produced a non-finite action (the previous targets should be held).
    NonFiniteAction { joint: usize },
}

impl From<EstimateError> for ControlError {
    fn from(e: EstimateError) -> Self {
        ControlError::Estimate(e)
    }
}

impl From<ActorError> for ControlError {
    fn from(e: ActorError) -> Self {
        ControlError::Actor(e)
    }
}

impl fmt::Display for ActorError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            ActorError::LayerCount { layers } => write!(f, "{layers} linear layers (1 to {} supported)", crate::MAX_LAYERS),
            ActorError::Width { width } => write!(f, "layer width {width} (1 to {} supported)", crate::MAX_WIDTH),
            ActorError::ParameterCount { expected, got } => write!(f, "{got} parameters, the sizes need {expected}"),
            ActorError::NormaliserLength { expected, got } => write!(f, "normaliser of {got} values for {expected} inputs"),
            ActorError::InputLength { expected, got } => write!(f, "observation of {got} values, the actor reads {expected}"),
            ActorError::OutputLength { expected, got } => write!(f, "action buffer of {got} values, the actor writes {expected}"),
            ActorError::Shape { agent, inputs, outputs, expected_inputs, expected_outputs } => write!(
                f,
                "{agent} actor maps {inputs} → {outputs} values, the {agent} agent needs {expected_inputs} → {expected_outputs}"
            ),
        }
    }
}

impl fmt::Display for ControlError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ControlError::Estimate(e) => write!(f, "sensors refused by the CAM estimator: {e}"),
            ControlError::NonFiniteSensor => write!(f, "non-finite base velocity or height"),
            ControlError::Actor(e) => write!(f, "policy: {e}"),
            ControlError::ObservationLength { expected, got } => {
                write!(f, "observation buffer of {got} values for {expected}")
            }
            ControlError::NonFiniteAction { joint } => write!(f, "non-finite action for joint {joint}"),
        }
    }
}
