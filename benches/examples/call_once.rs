//! Calls one generated function N times (for `valgrind --tool=callgrind` instruction counts):
//! `call_once FUNCTION N`.
use humanoid_dynamics::{f64 as g, NQ, NV};
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n: usize = args[2].parse().unwrap();
    let mut q = [0.1; NQ];
    q[3..7].copy_from_slice(&[0.0, 0.0, 0.0, 1.0]);
    let v = [0.2; NV];
    let mut m6 = [[0.0; NV]; 6];
    let mut mm = [[0.0; NV]; NV];
    let mut o = [0.0; NV];
    let mut s = 0.0;
    for k in 0..n {
        q[7] = k as f64 * 1e-3;
        match args[1].as_str() {
            "centroidal_map" => {
                g::centroidal_map(&q, &mut m6);
                s += m6[3][7];
            }
            "mass_matrix" => {
                g::mass_matrix(&q, &mut mm);
                s += mm[7][7];
            }
            "aba" => {
                g::aba(&q, &v, &v, &mut o);
                s += o[7];
            }
            "rnea" => {
                g::rnea(&q, &v, &v, &mut o);
                s += o[7];
            }
            "sincos" => {
                let (a, b) = libm::sincos(q[7]);
                s += a + b;
            }
            _ => panic!(),
        }
    }
    println!("{s}");
}
