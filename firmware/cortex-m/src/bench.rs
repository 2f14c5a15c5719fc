//! Benchmark regions for the instruction-count plugin (`firmware/scripts/region.c`).
//!
//! Each kernel runs twice between its own pair of marker functions: `bench_<k>_a_start/end` around
//! `ITERS_A` calls and `bench_<k>_b_start/end` around `ITERS_B` calls. The plugin counts the guest
//! instructions in each region; `(b − a) / (ITERS_B − ITERS_A)` is the cost of one call, loop and
//! `black_box` overhead included (a handful of instructions), marker overhead excluded.

use crate::control::{command, policy, sensors};
use crate::state::STATES;
use humanoid_control::{control_step, observe, ControlState};
use cam_estimator::{cam_estimate, cam_estimate_and_reference, cam_rate, centroidal_map, reference_cam};
use core::hint::black_box;

/// Calls in the first and the second region of every kernel.
pub const ITERS_A: u32 = 1;
/// See [`ITERS_A`].
pub const ITERS_B: u32 = 11;

/// Written by the markers, so that no two of them have the same body (the linker would fold them).
static mut MARK: u32 = 0;

macro_rules! markers {
    ($($name:ident = $id:expr;)*) => {$(
        #[no_mangle]
        #[inline(never)]
        pub extern "C" fn $name() {
            // SAFETY: single core, no interrupts; a volatile store to a static the program owns.
            unsafe { core::ptr::write_volatile(core::ptr::addr_of_mut!(MARK), $id) }
        }
    )*};
}

macro_rules! kernels {
    ($($kernel:ident: $a_start:ident $a_end:ident $b_start:ident $b_end:ident ($base:expr) => |$s:ident| $body:expr;)*) => {
        $(markers! { $a_start = $base; $a_end = $base + 1; $b_start = $base + 2; $b_end = $base + 3; })*
        /// Runs every kernel `ITERS_A` and `ITERS_B` times inside its marker pairs.
        pub fn run() {
            $(
                {
                    let $s = black_box(&STATES[2]);
                    $a_start();
                    for _ in 0..black_box(ITERS_A) { let _ = black_box($body); }
                    $a_end();
                    $b_start();
                    for _ in 0..black_box(ITERS_B) { let _ = black_box($body); }
                    $b_end();
                }
            )*
        }
        /// Kernel names, in the order of `run`.
        pub const KERNELS: &[&str] = &[$(stringify!($kernel)),*];
    };
}

/// The control step's inputs for the benchmark: the committed policy, tick 100 of the golden walk.
fn control_inputs() -> (humanoid_control::Policy<'static>, humanoid_control::Sensors, humanoid_control::VelocityCommand<f32>) {
    match policy() {
        Ok(p) => (p, sensors(100), command()),
        Err(_) => loop {},
    }
}

kernels! {
    cam_estimate: bench_cam_estimate_a_start bench_cam_estimate_a_end bench_cam_estimate_b_start bench_cam_estimate_b_end (10)
        => |s| cam_estimate(black_box(&s.q), black_box(&s.v));
    centroidal_map: bench_centroidal_map_a_start bench_centroidal_map_a_end bench_centroidal_map_b_start bench_centroidal_map_b_end (20)
        => |s| { let mut m = [[0.0f32; 24]; 6]; let r = centroidal_map(black_box(&s.q), &mut m); (r, black_box(m)) };
    reference_cam: bench_reference_cam_a_start bench_reference_cam_a_end bench_reference_cam_b_start bench_reference_cam_b_end (30)
        => |s| reference_cam(black_box(&s.q), black_box(&s.command));
    cam_estimate_and_reference: bench_joint_a_start bench_joint_a_end bench_joint_b_start bench_joint_b_end (40)
        => |s| { let mut m = [[0.0f32; 24]; 6]; let r = cam_estimate_and_reference(black_box(&s.q), black_box(&s.v), black_box(&s.command), &mut m); (r, black_box(m)) };
    cam_rate: bench_cam_rate_a_start bench_cam_rate_a_end bench_cam_rate_b_start bench_cam_rate_b_end (50)
        => |s| cam_rate(black_box(&s.q), black_box(&s.v), black_box(&s.a));
    generated_centroidal_momentum: bench_gen_momentum_a_start bench_gen_momentum_a_end bench_gen_momentum_b_start bench_gen_momentum_b_end (60)
        => |s| { let mut h = [0.0f32; 6]; humanoid_dynamics::f32::centroidal_momentum(black_box(&s.q), black_box(&s.v), &mut h); black_box(h) };
    generated_centroidal_map: bench_gen_map_a_start bench_gen_map_a_end bench_gen_map_b_start bench_gen_map_b_end (70)
        => |s| { let mut m = [[0.0f32; 24]; 6]; humanoid_dynamics::f32::centroidal_map(black_box(&s.q), &mut m); black_box(m) };
    control_step: bench_control_step_a_start bench_control_step_a_end bench_control_step_b_start bench_control_step_b_end (80)
        => |_s| { let (p, x, c) = black_box(control_inputs()); let mut st = black_box(ControlState::default()); control_step(&p, &x, &c, &mut st) };
    observe: bench_observe_a_start bench_observe_a_end bench_observe_b_start bench_observe_b_end (90)
        => |_s| { let (_, x, c) = black_box(control_inputs()); observe(&x, &c) };
    leg_actor: bench_leg_actor_a_start bench_leg_actor_a_end bench_leg_actor_b_start bench_leg_actor_b_end (100)
        => |_s| { let (p, _, _) = black_box(control_inputs()); let o = black_box([0.1f32; 49]); let mut a = [0.0f32; 10]; (p.leg.forward(&o, &mut a), black_box(a)) };
}
