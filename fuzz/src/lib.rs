//! The oracle shared by the fuzz targets: expand a declaration, then check that the output is Rust.
//!
//! No macro of `lagrange_compiler` may panic, and whatever it returns (`compile_error!`s, a stub, or the full
//! expansion) must be a non-empty sequence of items. The output is checked twice: as the token stream the compiler
//! would receive, and re-lexed from its printed text, which is what `cargo expand` and error messages show. Every
//! expansion runs on a thread with the 8 MiB stack rustc gives a proc macro ([`on_rustc_stack`]), so a recursion
//! that would overflow rustc's stack overflows here too; libFuzzer's `-timeout` and `-rss_limit_mb` bound the time
//! and memory of each input.

use proc_macro2::TokenStream;

/// The stack of the thread rustc expands proc macros on: its main thread's 8 MiB.
pub const RUSTC_STACK: usize = 8 << 20;

/// Runs `f` on a thread with [`RUSTC_STACK`] bytes of stack, and re-raises its panic on the caller's thread, so
/// libFuzzer reports it as a crash; an overflow aborts the process, which libFuzzer reports as a deadly signal.
pub fn on_rustc_stack(f: impl FnOnce() + Send) {
    std::thread::scope(|scope| {
        let thread = std::thread::Builder::new().stack_size(RUSTC_STACK).spawn_scoped(scope, f);
        match thread {
            Ok(handle) => {
                if let Err(panic) = handle.join() {
                    std::panic::resume_unwind(panic);
                }
            }
            Err(e) => panic!("cannot start the expansion thread: {e}"),
        }
    });
}

/// The four declaration macros.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Macro {
    /// `lagrangian!`.
    Lagrangian,
    /// `planar_chain!`.
    PlanarChain,
    /// `control_system!`.
    ControlSystem,
    /// `robot!`.
    Robot,
}

impl Macro {
    /// The macro named `name` (`lagrangian`, `planar_chain`, `control_system` or `robot`).
    pub fn named(name: &str) -> Option<Macro> {
        match name.trim() {
            "lagrangian" => Some(Macro::Lagrangian),
            "planar_chain" => Some(Macro::PlanarChain),
            "control_system" => Some(Macro::ControlSystem),
            "robot" => Some(Macro::Robot),
            _ => None,
        }
    }

    /// Expands `input` with this macro.
    pub fn expand(self, input: TokenStream, options: &lagrange_compiler::Options) -> TokenStream {
        match self {
            Macro::Lagrangian => lagrange_compiler::lagrangian_with(input, options),
            Macro::PlanarChain => lagrange_compiler::planar_chain_with(input, options),
            Macro::ControlSystem => lagrange_compiler::control_system_with(input, options),
            Macro::Robot => lagrange_compiler::robot_with(input, options),
        }
    }
}

/// Expands `input` with `which` and panics unless the output is a valid, non-empty Rust file.
pub fn check_macro(which: Macro, input: TokenStream, options: &lagrange_compiler::Options) {
    let output = which.expand(input.clone(), options);
    check_output(&input, &output);
}

/// Panics unless `output`, the expansion of `input`, is a valid, non-empty Rust file, as tokens and as text.
pub fn check_output(input: &TokenStream, output: &TokenStream) {
    let file = match syn::parse2::<syn::File>(output.clone()) {
        Ok(file) => file,
        Err(e) => panic!("the expansion is not valid Rust: {e}\ninput: {input}\noutput: {output}"),
    };
    assert!(!file.items.is_empty(), "the expansion is empty: neither items nor a `compile_error!`\ninput: {input}");
    let text = output.to_string();
    if let Err(e) = syn::parse_file(&text) {
        panic!("the printed expansion does not parse back: {e}\ninput: {input}\noutput: {text}");
    }
}

/// Writes `urdf` to this process's own directory and expands a `robot!` that reads it, checking the output.
pub fn check_urdf(urdf: &str) {
    let dir = std::env::temp_dir().join(format!("lagrange-fuzz-{}", std::process::id()));
    if std::fs::create_dir_all(&dir).and_then(|()| std::fs::write(dir.join("fuzzed.urdf"), urdf)).is_err() {
        return;
    }
    let options = lagrange_compiler::Options { manifest_dir: Some(dir), ..lagrange_compiler::Options::default() };
    let input = quote::quote!(
        /// A fuzzed robot.
        pub struct Fuzzed { urdf: "fuzzed.urdf" }
    );
    check_macro(Macro::Robot, input, &options);
}

/// Expands `input` with `lagrangian!` and panics unless the output is a valid, non-empty Rust file.
///
/// A panic inside the expander itself is reported by libFuzzer as a crash, like the panics here.
pub fn check_expansion(input: TokenStream) {
    check_macro(Macro::Lagrangian, input, &lagrange_compiler::Options::default());
}

/// Wraps line-oriented section contents into a `lagrangian!` declaration whose skeleton is always well formed.
///
/// The lines of `text` are, in order: the coordinates, the parameters (blank: no `parameters` section), the kinetic
/// energy, the potential energy, the dissipation function (blank or missing: none), then one `let` binding per line
/// written without `let` and `;` (`x = l * sin(th)`). Returns `None` when a line does not lex on its own (an
/// unbalanced delimiter or an unterminated literal), so every field stays inside its own section. Missing lines are
/// empty, which leaves the required sections empty: those inputs exercise the checker, not the derivation.
pub fn declaration(text: &str) -> Option<TokenStream> {
    let mut lines = text.split('\n');
    let mut field = || -> Option<TokenStream> { lines.next().unwrap_or("").parse().ok() };
    let coordinates = field()?;
    let parameters = field()?;
    let kinetic = field()?;
    let potential = field()?;
    let dissipation = field()?;
    let lets = lines.map(|line| line.parse::<TokenStream>().ok()).collect::<Option<Vec<_>>>()?;
    let parameters = (!parameters.is_empty()).then(|| quote::quote!(parameters: [#parameters],));
    let dissipation = (!dissipation.is_empty()).then(|| quote::quote!(dissipation: #dissipation,));
    Some(quote::quote! {
        /// A fuzzed system.
        pub struct Fuzzed {
            coordinates: [#coordinates],
            #parameters
            #(let #lets;)*
            kinetic: #kinetic,
            potential: #potential,
            #dissipation
        }
    })
}

/// Wraps line-oriented items into a `lagrangian!` declaration with rigid bodies, outputs and contacts, whose
/// skeleton is always well formed.
///
/// Each line starts with its kind, then its content: `coordinates a, b`, `parameters m = 1.0`, `let r = rot_z(a)`,
/// `body mass: m, position: [a, 0.0, 0.0], rotation: r, inertia: diag(i, i, i)` (the fields of one `Body { ... }`),
/// `gravity [0.0, 0.0, -g]`, `output tip = p`, `contact y`, `constraint x - y`, `kinetic ...`, `potential ...`.
/// Lines of other kinds are ignored. Returns `None` when a line's content does not lex on its own.
pub fn bodies_declaration(text: &str) -> Option<TokenStream> {
    let (mut coordinates, mut parameters, mut lets, mut bodies) = (None, None, Vec::new(), Vec::new());
    let (mut gravity, mut outputs, mut contacts, mut constraints) = (None, Vec::new(), Vec::new(), Vec::new());
    let (mut kinetic, mut potential) = (None, None);
    for line in text.lines() {
        let (kind, rest) = line.trim().split_once(' ').unwrap_or((line.trim(), ""));
        let tokens: TokenStream = rest.parse().ok()?;
        match kind {
            "coordinates" => coordinates = Some(tokens),
            "parameters" => parameters = Some(tokens),
            "let" => lets.push(tokens),
            "body" => bodies.push(tokens),
            "gravity" => gravity = Some(tokens),
            "output" => outputs.push(tokens),
            "contact" => contacts.push(tokens),
            "constraint" => constraints.push(tokens),
            "kinetic" => kinetic = Some(tokens),
            "potential" => potential = Some(tokens),
            _ => {}
        }
    }
    let coordinates = coordinates.unwrap_or_default();
    let parameters = parameters.map(|p| quote::quote!(parameters: [#p],));
    let gravity = gravity.map(|g| quote::quote!(gravity: #g,));
    let list = |name: &str, entries: &[TokenStream]| {
        let name = proc_macro2::Ident::new(name, proc_macro2::Span::call_site());
        (!entries.is_empty()).then(|| quote::quote!(#name: [#(#entries),*],))
    };
    let (outputs, contacts, constraints) =
        (list("outputs", &outputs), list("contacts", &contacts), list("constraints", &constraints));
    let kinetic = kinetic.map(|k| quote::quote!(kinetic: #k,));
    let potential = potential.map(|v| quote::quote!(potential: #v,));
    Some(quote::quote! {
        /// A fuzzed system of rigid bodies.
        pub struct Fuzzed {
            coordinates: [#coordinates],
            #parameters
            #(let #lets;)*
            bodies: [#(Body { #bodies }),*],
            #gravity
            #kinetic
            #potential
            #constraints
            #contacts
            #outputs
        }
    })
}
