use std::time::Instant;
use walker_derive::model;
const GOOD: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../models/crossed_frames.toml");

fn run(label: &str, from: &str, to: &str, derive: bool) {
    let good = std::fs::read_to_string(GOOD).unwrap();
    assert_eq!(good.matches(from).count(), 1, "{from}");
    let mut src = good.replace(from, to);
    if let Ok(extra) = std::env::var("EXTRA") {
        src.push_str(&extra.replace("\\n", "\n"));
    }
    let t = Instant::now();
    let m = model::parse_model("models/crossed_frames.toml", &src);
    let tp = t.elapsed();
    match m {
        Err(e) => println!(
            "{label}: parse {tp:?}: ERR {}",
            e.to_string().chars().take(300).collect::<String>()
        ),
        Ok(m) => {
            if derive {
                let t = Instant::now();
                let r = walker_derive::derive_equations(&m);
                println!(
                    "{label}: parse {tp:?} derive {:?}: {}",
                    t.elapsed(),
                    match r {
                        Ok(_) => "ok".to_string(),
                        Err(e) => e.to_string(),
                    }
                );
            } else {
                println!("{label}: parse {tp:?}: ok");
            }
        }
    }
}

#[test]
fn probe() {
    let arg = std::env::var("PROBE").unwrap_or_default();
    let d = |k: usize| {
        let mut s = String::from("frame2.theta");
        for _ in 0..k {
            s = format!("sqrt({s})");
        }
        s
    };
    match arg.as_str() {
        "sqrtI" => run(
            "sqrtI",
            r#"tip0 = ["-l", "0"], tip1 = ["0", "-l"], tip2 = ["l", "0"], tip3 = ["0", "l"] }
attach = { point = "tip0", to = "ground" }"#,
            r#"tip0 = ["-l", "((I))^(1/2)"], tip1 = ["0", "-l"], tip2 = ["l", "0"], tip3 = ["0", "l"] }
attach = { point = "tip0", to = "ground" }"#,
            true,
        ),
        "nest" => {
            for k in std::env::var("KS")
                .unwrap()
                .split(',')
                .map(|k| k.parse::<usize>().unwrap())
            {
                run(
                    &format!("nest{k}"),
                    r#"theta1 = "frame2.theta""#,
                    &format!("theta1 = \"{}\"", d(k)),
                    true,
                )
            }
        }
        _ => {
            run(
                "base",
                "name = \"crossed_frames\"",
                "name = \"crossed_frames\"",
                true,
            );
        }
    }
}
