//! Stack high-water mark of one call, by painting the stack below the current stack pointer.

use crate::control::{command, policy, sensors};
use crate::state::STATES;
use cam_estimator::{cam_estimate, cam_estimate_and_reference, cam_rate, centroidal_map, reference_cam};
use core::hint::black_box;
use core::ptr::{read_volatile, write_volatile};

/// The pattern painted below the stack pointer.
const PAINT: u32 = 0x5A5A_A5A5;
/// How far below the stack pointer the paint reaches (bytes); a call that uses all of it is reported as
/// `PAINT_BYTES` (saturated).
pub const PAINT_BYTES: usize = 16 * 1024;

/// Bytes of stack below this function's frame that `f` wrote to (its return address, saved registers,
/// locals and everything it calls). Interrupts must be off (they are: the firmware enables none).
#[inline(never)]
pub fn high_water(f: fn()) -> usize {
    let sp = cortex_m::register::msp::read() as usize;
    let bottom = sp - PAINT_BYTES;
    let mut p = bottom;
    while p < sp {
        // SAFETY: [bottom, sp) is free stack (below the live frames, above .bss: RAM is 128 KiB and the
        // statics are a few bytes) and nothing else runs.
        unsafe { write_volatile(p as *mut u32, PAINT) };
        p += 4;
    }
    f();
    let mut p = bottom;
    // SAFETY: as above; reading back our own paint.
    while p < sp && unsafe { read_volatile(p as *const u32) } == PAINT {
        p += 4;
    }
    sp - p
}

/// `(name, call)` for every function whose stack use is reported.
pub const CALLS: &[(&str, fn())] = &[
    ("cam_estimate", || {
        let s = black_box(&STATES[2]);
        let _ = black_box(cam_estimate(&s.q, &s.v));
    }),
    ("centroidal_map", || {
        let s = black_box(&STATES[2]);
        let mut m = [[0.0f32; 24]; 6];
        let _ = black_box(centroidal_map(&s.q, &mut m));
        black_box(&m);
    }),
    ("reference_cam", || {
        let s = black_box(&STATES[2]);
        let _ = black_box(reference_cam(&s.q, &s.command));
    }),
    ("cam_estimate_and_reference", || {
        let s = black_box(&STATES[2]);
        let mut m = [[0.0f32; 24]; 6];
        let _ = black_box(cam_estimate_and_reference(&s.q, &s.v, &s.command, &mut m));
        black_box(&m);
    }),
    ("cam_rate", || {
        let s = black_box(&STATES[2]);
        let _ = black_box(cam_rate(&s.q, &s.v, &s.a));
    }),
    ("control_step", || {
        if let Ok(p) = policy() {
            let (x, c) = (black_box(sensors(100)), black_box(command()));
            let mut state = humanoid_control::ControlState::default();
            let _ = black_box(humanoid_control::control_step(black_box(&p), &x, &c, &mut state));
        }
    }),
];
