//! A native FMI 2.0 co-simulation master for testing FMUs the way a C master
//! loads them (`dlopen`, `dlsym`, raw C calls):
//!
//! - `lifecycle <fmu-or-dir>`: the whole life cycle, errors included;
//! - `fuzz <fmu> --calls N --seed S [--trace]`: a reproducible random call
//!   sequence checked against the FMI 2.0 calling-sequence table;
//! - `cycles <fmu> --n N`: repeated dlopen/instantiate/free/dlclose with an
//!   RSS bound.

mod cycles;
mod fmi;
mod fmu;
mod fuzz;
mod inst;
mod lifecycle;
mod table;

const USAGE: &str = "usage:
  native-master lifecycle <fmu-or-extracted-dir>
  native-master fuzz <fmu-or-dir> [--calls N] [--seed S] [--trace]
  native-master cycles <fmu-or-dir> [--n N]";

fn opt<T: std::str::FromStr>(args: &[String], name: &str, default: T) -> Result<T, String> {
    match args.iter().position(|a| a == name) {
        None => Ok(default),
        Some(i) => {
            let v = args.get(i + 1).ok_or(format!("{name} needs a value"))?;
            // Accept 1e6 for counts.
            v.parse::<T>()
                .or_else(|_| {
                    v.parse::<f64>()
                        .map_err(|_| ())
                        .and_then(|f| format!("{}", f as u64).parse::<T>().map_err(|_| ()))
                })
                .map_err(|_| format!("bad value for {name}: {v}"))
        }
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let code = match (args.first().map(String::as_str), args.get(1)) {
        (Some("lifecycle"), Some(p)) => lifecycle::run(p),
        (Some("fuzz"), Some(p)) => match (
            opt(&args, "--calls", 1_000_000u64),
            opt(&args, "--seed", 1u64),
        ) {
            (Ok(n), Ok(s)) => fuzz::run(p, n, s, args.iter().any(|a| a == "--trace")),
            (Err(e), _) | (_, Err(e)) => {
                eprintln!("{e}\n{USAGE}");
                2
            }
        },
        (Some("cycles"), Some(p)) => match opt(&args, "--n", 2000usize) {
            Ok(n) => cycles::run(p, n),
            Err(e) => {
                eprintln!("{e}\n{USAGE}");
                2
            }
        },
        _ => {
            eprintln!("{USAGE}");
            2
        }
    };
    std::process::exit(code);
}
