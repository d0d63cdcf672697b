//! Hand-run timing of the smooth ISA (no assertion on time):
//! `cargo test -p environment --release --test timing -- --ignored --nocapture`.

use std::hint::black_box;
use std::time::Instant;

use environment::air_data::calibrated_airspeed_from_true;
use environment::{Atmosphere, ExactIsa, SmoothIsa};

fn ns_per_eval(name: &str, from: f64, to: f64, f: &dyn Fn(f64) -> f64) -> f64 {
    const N: u32 = 4_000_000;
    let step = (to - from) / f64::from(N);
    let mut acc = 0.0;
    // warm-up
    for i in 0..N / 10 {
        acc += f(black_box(from + f64::from(i) * step));
    }
    let start = Instant::now();
    for i in 0..N {
        acc += f(black_box(from + f64::from(i) * step));
    }
    let ns = start.elapsed().as_secs_f64() * 1e9 / f64::from(N);
    black_box(acc);
    println!("{name:<42} {from:>7} … {to:>7} m: {ns:6.1} ns/eval");
    ns
}

#[test]
#[ignore = "timing, run by hand in --release"]
fn smooth_isa_timing() {
    let smooth = SmoothIsa::default();
    let exact = ExactIsa::default();
    let s = |h: f64| {
        let a = smooth.at_geopotential(h);
        a.density + a.speed_of_sound + a.dynamic_viscosity
    };
    let g = |h: f64| {
        let a = smooth.at_geometric(h);
        a.density + a.speed_of_sound + a.dynamic_viscosity
    };
    let e = |h: f64| {
        let a = exact.at_geopotential(h);
        a.density + a.speed_of_sound + a.dynamic_viscosity
    };
    let dynamic: Box<dyn Atmosphere> = Box::new(SmoothIsa::default());
    let d = |h: f64| dynamic.at_geometric(h).density;
    ns_per_eval("SmoothIsa::at_geopotential (troposphere)", 0.0, 6_000.0, &s);
    ns_per_eval(
        "SmoothIsa::at_geopotential (tropopause)",
        8_000.0,
        14_000.0,
        &s,
    );
    ns_per_eval(
        "SmoothIsa::at_geopotential (20 km knee)",
        16_000.0,
        24_000.0,
        &s,
    );
    ns_per_eval("SmoothIsa::at_geopotential (sweep)", 0.0, 30_000.0, &s);
    ns_per_eval("SmoothIsa::at_geometric (sweep)", 0.0, 30_000.0, &g);
    ns_per_eval("dyn Atmosphere::at_geometric (sweep)", 0.0, 30_000.0, &d);
    ns_per_eval("ExactIsa::at_geopotential (sweep)", 0.0, 30_000.0, &e);
    let c = |v: f64| calibrated_airspeed_from_true(v, 70_000.0, 260.0);
    ns_per_eval("calibrated_airspeed_from_true", 10.0, 200.0, &c);
}
