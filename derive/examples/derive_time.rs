//! Derives each model file given on the command line and prints the time each stage takes:
//! `cargo run --release -p walker-derive --example derive_time -- models/*.toml`.
use std::time::Instant;

fn main() {
    for path in std::env::args().skip(1) {
        let t0 = Instant::now();
        let model = match walker_derive::model::load(std::path::Path::new(&path)) {
            Ok(m) => m,
            Err(e) => {
                eprintln!("{e}");
                continue;
            }
        };
        let t1 = Instant::now();
        let eq = match walker_derive::derive_equations(&model) {
            Ok(eq) => eq,
            Err(e) => {
                eprintln!("{e}");
                continue;
            }
        };
        let t2 = Instant::now();
        let src = walker_derive::emit::emit(&eq).map(|s| s.len()).unwrap_or(0);
        let t3 = Instant::now();
        println!(
            "{path}: parse {:.1} ms, derive {:.1} ms, emit {:.1} ms ({src} bytes)",
            (t1 - t0).as_secs_f64() * 1e3,
            (t2 - t1).as_secs_f64() * 1e3,
            (t3 - t2).as_secs_f64() * 1e3
        );
    }
}
