//! Firmware for a Cortex-M4F (QEMU `mps2-an386`) or Cortex-M7 (`mps2-an500`): runs the onboard CAM
//! estimator (`cam-estimator`, f32) on the golden states the host computed and the whole control step
//! (`humanoid-control` with the committed policy) over the host's golden walking sequence, compares every
//! output bit for bit, checks the refusals of bad input, runs the benchmark regions for the instruction-count
//! plugin and reports the stack high-water mark of each call. Output goes over semihosting; QEMU exits
//! 0 only when every output is bit-identical to the host's and every refusal is as documented.
#![no_std]
#![no_main]

mod bench;
mod check;
mod control;
#[rustfmt::skip]
mod control_golden;
#[rustfmt::skip]
mod golden;
mod stack;
mod state;

use cortex_m_rt::{entry, exception, ExceptionFrame};
use cortex_m_semihosting::{debug, hprintln};
use panic_semihosting as _;

#[entry]
fn main() -> ! {
    hprintln!("cam-firmware: {} golden cases", golden::CASES.len());
    let failures = check::golden_cases() + check::refusals() + control::golden_sequence();
    bench::run();
    hprintln!(
        "bench: {} kernels, regions of {} and {} calls",
        bench::KERNELS.len(),
        bench::ITERS_A,
        bench::ITERS_B
    );
    for (name, call) in stack::CALLS {
        let used = stack::high_water(*call);
        let note = if used >= stack::PAINT_BYTES { " (saturated)" } else { "" };
        hprintln!("stack {} {} bytes{}", name, used, note);
    }
    if failures == 0 {
        hprintln!("PASS: every output bit-identical to the host");
        debug::exit(debug::EXIT_SUCCESS);
    } else {
        hprintln!("FAIL: {} mismatches", failures);
        debug::exit(debug::EXIT_FAILURE);
    }
    loop {}
}

#[exception]
unsafe fn HardFault(frame: &ExceptionFrame) -> ! {
    hprintln!("HardFault at pc={:#010x}", frame.pc());
    debug::exit(debug::EXIT_FAILURE);
    loop {}
}
