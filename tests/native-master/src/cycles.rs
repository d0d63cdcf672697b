//! `cycles`: dlopen → instantiate → step → free → dlclose, many times in one
//! process (every fourth cycle on a fresh worker thread that then exits),
//! checking that the resident set size stops growing.

use crate::fmi::*;
use crate::fmu::Fmu;
use crate::inst::Inst;

/// Allowed RSS growth between cycle 200 and the last cycle.
pub const RSS_BOUND_BYTES: i64 = 1 << 20;

fn rss_bytes() -> i64 {
    let s = std::fs::read_to_string("/proc/self/statm").unwrap_or_default();
    let pages: i64 = s
        .split_whitespace()
        .nth(1)
        .and_then(|x| x.parse().ok())
        .unwrap_or(0);
    pages * unsafe { libc::sysconf(libc::_SC_PAGESIZE) } as i64
}

fn one_cycle(fmu: &Fmu) -> Result<(), String> {
    let api = unsafe { Api::load(&fmu.lib_path)? };
    let r = (|| {
        let inst = Inst::new(&api, fmu, "cycle")?;
        let t0 = fmu.default_start_time();
        let ok = inst.setup(t0) == OK
            && inst.enter_init() == OK
            && inst.exit_init() == OK
            && inst.do_step(t0, fmu.step_size()) == OK;
        let snap = inst.snapshot();
        let problems = inst.env.problems();
        inst.free();
        if !ok {
            return Err("setup/init/step did not return fmi2OK".to_string());
        }
        snap?;
        if !problems.is_empty() {
            return Err(problems.join("; "));
        }
        Ok(())
    })();
    let c = unsafe { api.close() };
    if c != 0 {
        return Err(format!("dlclose returned {c}: {}", unsafe { dlerror() }));
    }
    r
}

pub fn run(path: &str, n: usize) -> i32 {
    let fmu = match Fmu::open(std::path::Path::new(path)) {
        Ok(f) => f,
        Err(e) => {
            println!("FAIL - open {path}: {e}");
            return 1;
        }
    };
    println!("# cycles {}: {n} x (dlopen, instantiate, init, step, free, dlclose), every 4th on a new thread", fmu.md.model_name);
    let t = std::time::Instant::now();
    let mut rss_at_200 = None;
    let mut errors = Vec::new();
    let mut threads = 0;
    for i in 0..n {
        let r = if i % 4 == 3 {
            threads += 1;
            std::thread::scope(|s| s.spawn(|| one_cycle(&fmu)).join())
                .unwrap_or_else(|_| Err("worker thread panicked".into()))
        } else {
            one_cycle(&fmu)
        };
        if let Err(e) = r {
            if errors.len() < 5 {
                errors.push(format!("cycle {i}: {e}"));
            }
        }
        if i + 1 == 200.min(n) {
            rss_at_200 = Some(rss_bytes());
        }
        if (i + 1) % 500 == 0 || i + 1 == n {
            println!(
                "#   cycle {:>5}: RSS {:.2} MiB",
                i + 1,
                rss_bytes() as f64 / 1048576.0
            );
        }
    }
    let end = rss_bytes();
    let start = rss_at_200.unwrap_or(end);
    let growth = end - start;
    println!(
        "# {n} cycles ({threads} on worker threads) in {:.2} s; RSS at cycle 200: {:.2} MiB, at cycle {n}: {:.2} MiB, growth {} KiB (bound {} KiB)",
        t.elapsed().as_secs_f64(),
        start as f64 / 1048576.0,
        end as f64 / 1048576.0,
        growth / 1024,
        RSS_BOUND_BYTES / 1024
    );
    let mut fail = false;
    for e in &errors {
        println!("FAIL - {e}");
        fail = true;
    }
    if let Some(r) = bad_env_report() {
        println!("FAIL - {r}");
        fail = true;
    }
    if growth > RSS_BOUND_BYTES {
        println!(
            "FAIL - RSS grew by {} KiB between cycle 200 and {n} (bound {} KiB)",
            growth / 1024,
            RSS_BOUND_BYTES / 1024
        );
        fail = true;
    }
    if fail {
        1
    } else {
        println!("ok   - {n} cycles, RSS growth within bound");
        0
    }
}
