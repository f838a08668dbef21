//! Times `lagrangian` on the planar chains of 1 to 10 links, as `benches/derivation.rs` does but without building
//! the facade: `time_derivation [seconds per size] [largest n]`. Prints the median and the fastest of batches, in
//! ms. `time_derivation 5 2` times the double pendulum alone, for a profiler.

use std::hint::black_box;
use std::time::{Duration, Instant};

fn main() {
    let seconds: f64 = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(1.0);
    let largest: usize = std::env::args().nth(2).and_then(|a| a.parse().ok()).unwrap_or(10);
    println!("{:>3} {:>10} {:>10}", "n", "median ms", "min ms");
    for n in (1..=largest).filter(|&n| largest > 2 || n == largest) {
        let name = quote::format_ident!("Chain{}", n);
        let input = lagrange_compiler::chain_declaration(&name, n);
        // Warm-up, then batches of one run each until the time is spent.
        let warm = Instant::now();
        while warm.elapsed() < Duration::from_secs_f64(seconds / 4.0) {
            black_box(lagrange_compiler::lagrangian(black_box(input.clone())));
        }
        let mut times = Vec::new();
        let start = Instant::now();
        while start.elapsed() < Duration::from_secs_f64(seconds) || times.len() < 5 {
            let t = Instant::now();
            black_box(lagrange_compiler::lagrangian(black_box(input.clone())));
            times.push(t.elapsed().as_secs_f64() * 1e3);
        }
        times.sort_by(f64::total_cmp);
        println!("{n:>3} {:>10.3} {:>10.3}", times[times.len() / 2], times[0]);
    }
}
