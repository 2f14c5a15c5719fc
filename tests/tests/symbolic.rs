//! The symbolic pipeline on arbitrary robots: every function of the generator's catalogue,
//! recorded on symbols for a random URDF tree and evaluated by the graph interpreter, equals the
//! f64 reference at a random state (1e-12 relative to the output's largest entry). The simplifier
//! and the emitter's input are thereby checked on structures far from the humanoid.

use codegen::algorithms::rnea::rnea;
use codegen::catalogue;
use codegen::symbolic::{record, Node, Sym};
use codegen::Scalar;
use oracle_tests::{random_robot, random_state, reference_output, relative_error, Rng};
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn recorded_functions_equal_the_reference(seed in any::<u64>()) {
        let mut rng = Rng::new(seed);
        let model = random_robot(&mut rng);
        let (q, v, a) = random_state(&model, &mut rng);
        let contact: Vec<String> = model.frames.iter().map(|f| f.name.clone()).collect();
        let tau = rnea(&model, &q, &v, &a);
        for f in catalogue::functions(&model, &contact).unwrap() {
            let third: &[f64] = if f.inputs.get(2).is_some_and(|i| i.0 == "tau") { &tau } else { &a };
            let inputs: Vec<&[f64]> = [&q[..], &v[..], third][..f.inputs.len()].to_vec();
            let got: Vec<f64> = f.evaluate(&inputs).concat();
            let expected = reference_output(&model, &contact, &f.name, &q, &v, &a, &tau);
            let e = relative_error(&got, &expected, 1e-300);
            prop_assert!(e <= 1e-12, "{}: {e:e}", f.name);
        }
    }
}

#[test]
fn simplification_rules() {
    let (graph, out) = record(|| {
        let x = Sym::input(0, 0);
        let y = Sym::input(0, 1);
        let zero = Sym::zero();
        let one = Sym::one();
        vec![
            x * zero,                // 0
            x * one,                 // x
            x + zero,                // x
            x - x,                   // 0
            -(-x),                   // x
            x * Sym::constant(-1.0), // -x
            (-x) * (-y),             // x*y
            y * x,                   // x*y (canonical order)
            x.sin(),
            x.sin(),                                       // the same node
            Sym::constant(2.0) * Sym::constant(3.0),       // 6
            x - (-y),                                      // x + y
            Sym::constant(2.0) * x - (x + x),              // 0
            Sym::constant(3.0) * (Sym::constant(5.0) * x), // 15·x
        ]
    });
    let n = |s: Sym| graph.node(s.0);
    let x = out[1];
    assert_eq!(n(out[0]).constant(), Some(0.0));
    assert_eq!(out[1], out[2]);
    assert_eq!(n(out[3]).constant(), Some(0.0));
    assert_eq!(out[4], x);
    assert_eq!(n(out[5]), Node::Neg(x.0));
    assert_eq!(out[6], out[7]);
    assert!(matches!(n(out[6]), Node::Mul(..)));
    assert_eq!(out[8], out[9]);
    assert_eq!(n(out[10]).constant(), Some(6.0));
    assert!(matches!(n(out[11]), Node::Add(..)));
    assert_eq!(n(out[12]).constant(), Some(0.0));
    match n(out[13]) {
        Node::Mul(a, b) => {
            let (c, y) = if a == x.0 { (b, a) } else { (a, b) };
            assert_eq!((graph.node(c).constant(), y), (Some(15.0), x.0));
        }
        other => panic!("3·(5·x) is {other:?}"),
    }
}
