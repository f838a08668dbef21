//! Times `robot!`'s expansion of the committed robots with and without `derivatives: true`, and counts the tokens
//! it writes: `robot_expansion [seconds per case]`. Prints the median and the fastest run in ms, and the size of the
//! expansion as text, the front end's part of a build (rustc then type-checks every function and code-generates
//! only those a crate calls).

use std::hint::black_box;
use std::time::{Duration, Instant};

fn main() {
    let seconds: f64 = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(2.0);
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let options = lagrange_compiler::Options { manifest_dir: Some(root), ..Default::default() };
    println!("{:<8} {:<12} {:>10} {:>10} {:>12}", "robot", "derivatives", "median ms", "min ms", "text bytes");
    for (name, path) in
        [("panda", "robots/panda/panda.urdf"), ("ur5", "robots/ur5/ur5.urdf"), ("kinova", "robots/kinova/kinova.urdf")]
    {
        for derivatives in [false, true] {
            let input: proc_macro2::TokenStream =
                format!("pub struct Robot {{ urdf: {path:?}, derivatives: {derivatives} }}").parse().expect("tokens");
            let size = lagrange_compiler::robot_with(input.clone(), &options).to_string().len();
            let mut times = Vec::new();
            let start = Instant::now();
            while start.elapsed() < Duration::from_secs_f64(seconds) || times.len() < 3 {
                let t = Instant::now();
                black_box(lagrange_compiler::robot_with(black_box(input.clone()), &options));
                times.push(t.elapsed().as_secs_f64() * 1e3);
            }
            times.sort_by(f64::total_cmp);
            println!("{name:<8} {derivatives:<12} {:>10.1} {:>10.1} {size:>12}", times[times.len() / 2], times[0]);
        }
    }
}
