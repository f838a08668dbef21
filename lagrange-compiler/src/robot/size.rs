//! The size of a robot's expansion, estimated from its tree before anything is derived, and the refusal of a robot
//! whose build would need more memory than a build may use.
//!
//! Most of a long robot's expansion is quadratic in its joints: the mass matrix M (one entry per pair of a joint and
//! a joint beyond it) written twice (`mass_matrix`, `mass_matrix_and_bias`), the Coriolis matrix C (n² entries),
//! and with `derivatives: true` the inverse dynamics' Jacobians. rustc parses and type-checks every generated
//! function, called or not, so that its memory grows with the whole expansion: the estimate counts the pairs of
//! joints (cheap, from the tree) and turns them into tokens and memory by the measured rates of serial chains
//! (BENCHMARKS.md, "Long serial chains in `robot!`"), where every pair is present.

use super::tree::Tree;

/// The memory a build may use by default, in GB: three quarters of a user's machine of 8 GB, the rest for its system,
/// its editor and the other crates cargo builds beside it.
pub(crate) const DEFAULT_BUILD_MEMORY_GB: f64 = 6.0;

/// The expansion's tokens, and those of its largest function (C, or with `derivatives: true` the inverse
/// dynamics' Jacobians): a constant part, then per pair of joints (M's entries) and per joint, fitted to serial
/// chains of 10 to 100 revolute links (`cargo run -p lagrange-compiler --example chain_sizes N`), within 12 %; with
/// `derivatives: true`, of 10 to 60 links.
const RATES: Rates = Rates { base: 98_000.0, per_pair: 640.0, per_joint: 12_000.0 };
const LARGEST_RATES: Rates = Rates { base: 0.0, per_pair: 350.0, per_joint: 3_450.0 };
const DERIVATIVE_RATES: Rates = Rates { base: 395_000.0, per_pair: 1_880.0, per_joint: 3_700.0 };
const DERIVATIVE_LARGEST_RATES: Rates = Rates { base: 0.0, per_pair: 850.0, per_joint: 5_470.0 };

/// rustc's peak memory in GB building a crate with a robot: a part that grows with the expansion and one that grows
/// as the square of its largest function (each function is analysed whole, its locals against its statements),
/// `BASE_GB + GB_PER_MILLION · T + GB_PER_MILLION_SQUARED · T_largest²` for T in millions of tokens, fitted to a
/// user crate building chains of 40, 60 and 100 links in debug (0.83, 1.95 and 8.0 GB; release took as much) by
/// `scripts/long-chains.sh --build`, then times `MARGIN`, the largest ratio measured of a build's peak to the fit
/// (91 links: 7.09 GB against 5.99).
const BASE_GB: f64 = 0.1;
const GB_PER_MILLION: f64 = 0.45;
const GB_PER_MILLION_SQUARED: f64 = 1.31;
const MARGIN: f64 = 1.2;

/// The tokens of an expansion as a function of its size.
struct Rates {
    base: f64,
    per_pair: f64,
    per_joint: f64,
}

impl Rates {
    /// The rates of the whole expansion and of its largest function.
    fn of(derivatives: bool) -> (&'static Rates, &'static Rates) {
        if derivatives { (&DERIVATIVE_RATES, &DERIVATIVE_LARGEST_RATES) } else { (&RATES, &LARGEST_RATES) }
    }

    /// The tokens of `pairs` pairs of joints over `joints` joints.
    fn tokens(&self, pairs: usize, joints: usize) -> f64 {
        self.base + self.per_pair * pairs as f64 + self.per_joint * joints as f64
    }
}

/// rustc's estimated peak memory in GB for an expansion of `tokens` whose largest function has `largest`.
fn memory_gb(tokens: f64, largest: f64) -> f64 {
    let (t, l) = (tokens / 1e6, largest / 1e6);
    MARGIN * (BASE_GB + GB_PER_MILLION * t + GB_PER_MILLION_SQUARED * l * l)
}

/// The estimated size of a robot's expansion and of its build.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Estimate {
    /// The moving joints' velocities.
    pub(crate) joints: usize,
    /// The pairs of velocities one of which moves the other's link (M's distinct entries).
    pub(crate) pairs: usize,
    /// The expansion's tokens.
    pub(crate) tokens: f64,
    /// The share of the tokens quadratic in the joints.
    pub(crate) quadratic: f64,
    /// rustc's peak memory, in GB.
    pub(crate) memory_gb: f64,
}

/// The estimate for `tree`, with the partial derivatives when `derivatives`.
pub(crate) fn estimate(tree: &Tree, derivatives: bool) -> Estimate {
    let joints = tree.dof();
    let pairs: usize = tree
        .joints
        .iter()
        .map(|j| j.nv() * tree.path(tree.link(&j.child)).iter().map(|&k| tree.joints[k].nv()).sum::<usize>())
        .sum();
    let (rates, largest) = Rates::of(derivatives);
    let tokens = rates.tokens(pairs, joints);
    let quadratic = rates.per_pair * pairs as f64 / tokens;
    Estimate { joints, pairs, tokens, quadratic, memory_gb: memory_gb(tokens, largest.tokens(pairs, joints)) }
}

/// The largest serial chain of revolute joints (every pair present) whose estimate fits in `memory_gb`.
pub(crate) fn largest_chain(memory_gb: f64, derivatives: bool) -> usize {
    let (rates, largest) = Rates::of(derivatives);
    let fits = |n: usize| {
        let pairs = n * (n + 1) / 2;
        self::memory_gb(rates.tokens(pairs, n), largest.tokens(pairs, n)) <= memory_gb
    };
    let mut n = 0;
    while fits(n + 1) {
        n += 1;
    }
    n
}

/// Why `robot!` refuses a robot whose estimate exceeds `memory_gb`, with what to do instead; `None` when it fits.
pub(crate) fn refusal(tree: &Tree, written: &str, derivatives: bool, memory_gb: f64) -> Option<String> {
    let e = estimate(tree, derivatives);
    if e.memory_gb <= memory_gb {
        return None;
    }
    let split = match largest_chain(memory_gb, derivatives) {
        0 => "split the robot".to_owned(),
        chain => format!("split the robot into parts of at most {chain} joints in a chain"),
    };
    let derivative_advice = if derivatives {
        format!(
            "; without `derivatives: true` (the inverse dynamics' Jacobians, n² entries) it would need about {:.1} GB",
            estimate(tree, false).memory_gb
        )
    } else {
        String::new()
    };
    let matrices = if derivatives {
        "the mass and Coriolis matrices and the inverse dynamics' Jacobians"
    } else {
        "the mass and Coriolis matrices"
    };
    Some(format!(
        "{written}: {} moving joints are too many for one `robot!` within {memory_gb} GB of build memory: the \
         expansion would be about {:.1} million tokens, which rustc would need about {:.2} GB to compile, {:.0} % of \
         it {matrices} ({} pairs of joints, entries rustc type-checks even where they are not \
         called){derivative_advice}; lock the joints that need not move (`locked: [...]` holds them fixed, as \
         `type=\"fixed\"` in the file would), {split}, or \
         raise the limit with `build_memory: {:.0}` on a machine with that much memory",
        e.joints,
        e.tokens / 1e6,
        e.memory_gb,
        100.0 * e.quadratic,
        e.pairs,
        e.memory_gb.ceil(),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A URDF of `n` revolute links, axes x, y, z in turn, as `scripts/long-chains.sh` writes it.
    fn chain(n: usize) -> String {
        let mut s = format!("<?xml version=\"1.0\"?>\n<robot name=\"chain{n}\"><link name=\"l0\"/>\n");
        for i in 1..=n {
            let axis = ["1 0 0", "0 1 0", "0 0 1"][i % 3];
            s += &format!(
                "<link name=\"l{i}\"><inertial><origin xyz=\"0 0 0.05\" rpy=\"0 0 0\"/><mass value=\"0.5\"/>\
                 <inertia ixx=\"0.001\" ixy=\"0\" ixz=\"0\" iyy=\"0.001\" iyz=\"0\" izz=\"0.0005\"/></inertial></link>\n\
                 <joint name=\"j{i}\" type=\"revolute\"><parent link=\"l{}\"/><child link=\"l{i}\"/><origin \
                 xyz=\"0 0 0.1\" rpy=\"0 0 0\"/><axis xyz=\"{axis}\"/></joint>\n",
                i - 1
            );
        }
        s + "</robot>\n"
    }

    /// The tokens of `tokens`, groups counted with their contents.
    fn count(tokens: proc_macro2::TokenStream) -> usize {
        tokens
            .into_iter()
            .map(|t| if let proc_macro2::TokenTree::Group(g) = t { 1 + count(g.stream()) } else { 1 })
            .sum()
    }

    /// `robot!` on the chain of `n` links with the extra sections `sections`, from a file in a fresh directory.
    fn expand(n: usize, sections: &str) -> proc_macro2::TokenStream {
        let dir = std::env::temp_dir().join(format!("lagrange-size-{}-{n}-{}", std::process::id(), sections.len()));
        std::fs::create_dir_all(&dir).expect("a temporary directory");
        std::fs::write(dir.join("chain.urdf"), chain(n)).expect("the file is written");
        let options = crate::Options { manifest_dir: Some(dir.clone()), ..Default::default() };
        let input = format!("pub struct Chain {{ urdf: \"chain.urdf\", {sections} }}").parse().expect("tokens");
        let output = crate::robot_with(input, &options);
        let _ = std::fs::remove_dir_all(&dir);
        output
    }

    #[test]
    fn a_chain_has_every_pair_of_joints() {
        let tree = super::super::urdf::read(&chain(12), &[]).expect("the chain reads");
        let e = estimate(&tree, false);
        assert_eq!((e.joints, e.pairs), (12, 12 * 13 / 2));
    }

    #[test]
    fn the_estimate_is_within_a_quarter_of_a_chains_expansion() {
        for (n, derivatives) in [(10, false), (30, false), (30, true)] {
            let tree = super::super::urdf::read(&chain(n), &[]).expect("the chain reads");
            let estimated = estimate(&tree, derivatives).tokens;
            let actual = count(expand(n, &format!("derivatives: {derivatives}"))) as f64;
            let ratio = estimated / actual;
            assert!((0.8..=1.25).contains(&ratio), "{n} links, derivatives {derivatives}: {estimated} / {actual}");
        }
    }

    #[test]
    fn the_largest_chain_fits_and_one_more_joint_is_refused_before_deriving() {
        for derivatives in [false, true] {
            let n = largest_chain(DEFAULT_BUILD_MEMORY_GB, derivatives);
            assert!(n > 16, "{n}");
            let fits = super::super::urdf::read(&chain(n), &[]).expect("the chain reads");
            assert_eq!(refusal(&fits, "chain.urdf", derivatives, DEFAULT_BUILD_MEMORY_GB), None);
            let beyond = super::super::urdf::read(&chain(n + 1), &[]).expect("the chain reads");
            let message = refusal(&beyond, "chain.urdf", derivatives, DEFAULT_BUILD_MEMORY_GB).expect("refused");
            assert!(message.contains(&format!("{} moving joints", n + 1)), "{message}");
            assert!(message.contains(&format!("at most {n} joints")), "{message}");
        }
        // The refusal comes from the tree alone: the expansion is the error and the stub, not the robot's code.
        let n = largest_chain(DEFAULT_BUILD_MEMORY_GB, false) + 1;
        let start = std::time::Instant::now();
        let output = expand(n, "").to_string();
        let shown = &output[..output.len().min(2000)];
        assert!(output.contains("compile_error") && output.contains("moving joints are too many"), "{shown}");
        assert!(output.len() < 100_000, "{} bytes", output.len());
        assert!(start.elapsed().as_secs_f64() < 5.0, "{:?}", start.elapsed());
    }

    #[test]
    fn every_committed_robot_is_accepted_with_its_derivatives() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots");
        for (name, floating) in
            [("panda", false), ("ur5", false), ("kinova", false), ("g1", true), ("anymal", true), ("solo12", true)]
        {
            let text = std::fs::read_to_string(root.join(format!("{name}/{name}.urdf"))).expect("the file reads");
            let tree = super::super::urdf::read(&text, &[]).expect("the robot reads");
            let tree = if floating { tree.with_floating_base().expect("it floats") } else { tree };
            let e = estimate(&tree, true);
            assert_eq!(refusal(&tree, name, true, DEFAULT_BUILD_MEMORY_GB), None, "{name}: {e:?}");
        }
    }

    #[test]
    fn build_memory_moves_the_limit() {
        let refused = expand(12, "build_memory: 0.25").to_string();
        assert!(refused.contains("within 0.25 GB of build memory"), "{}", &refused[..refused.len().min(2000)]);
        assert!(refused.contains("at most 8 joints"), "{}", &refused[..refused.len().min(2000)]);
        let accepted = expand(12, "build_memory: 16").to_string();
        assert!(!accepted.contains("compile_error"), "{}", &accepted[..accepted.len().min(2000)]);
    }
}
