//! The names visible to an expression while it is lowered, built from the declared name classes.
//!
//! Invariants: the primary class (coordinates of `lagrangian!`, states of `control_system!`) resolves to
//! [`Var::Coord`] in order, parameters to [`Var::Param`], inputs to [`Var::Input`], `t` to [`Var::Time`] only in a
//! scope that declares time; a `let` resolves to its lowered value once bound; messages name each class in its own
//! words ("states are …", "inputs are …").

use std::collections::{HashMap, HashSet};

use super::lowered::Value;
use super::namespace::NameKind;
use super::symbol::CONSTANTS;
use crate::ctxt::{closest, name_list};
use crate::symbolic::Var;

/// What `t` is when a scope does not declare time, for `lagrangian!`'s other users.
const NO_TIME: &str = "explicit time `t` is not supported: energies must not depend on time explicitly; model a drive \
                       as a coordinate or apply it as an input force";

/// The names visible to an expression.
pub struct Scope {
    /// The class of the primary names: coordinates or states.
    primary: NameKind,
    pub(super) coordinates: Vec<String>,
    parameters: Vec<String>,
    inputs: Vec<String>,
    /// Whether `t` names time.
    time: bool,
    /// Whether the declaration could declare inputs it has not, for the hint of an unknown name.
    inputs_declarable: bool,
    /// The message for `t` in a scope without time.
    time_rejection: &'static str,
    /// The message for `dot` in a scope without time derivatives; `None` where `dot` is allowed.
    dot_rejection: Option<&'static str>,
    pub(super) lets: HashMap<String, Value>,
    /// Every `let` of the declaration, bound yet or not, to tell "used before its binding" from "unknown".
    pub(super) all_lets: HashSet<String>,
    /// Names whose declaration or binding failed: their uses are silent, the error was reported once.
    pub(super) poisoned: HashSet<String>,
    /// Every declared name an expression has used so far, for the warnings about names nothing uses.
    used: std::cell::RefCell<HashSet<String>>,
}

impl Scope {
    /// A scope with these coordinates and parameters; `later_lets` names every `let` of the declaration.
    #[must_use]
    pub fn new(coordinates: Vec<String>, parameters: Vec<String>, later_lets: HashSet<String>) -> Scope {
        Scope {
            primary: NameKind::Coordinate,
            coordinates,
            parameters,
            inputs: Vec::new(),
            time: false,
            inputs_declarable: false,
            time_rejection: NO_TIME,
            dot_rejection: None,
            lets: HashMap::new(),
            all_lets: later_lets,
            poisoned: HashSet::new(),
            used: std::cell::RefCell::new(HashSet::new()),
        }
    }

    /// The scope whose primary names are of another class, such as the states of a control system.
    #[must_use]
    pub(crate) fn with_primary(mut self, kind: NameKind) -> Scope {
        self.primary = kind;
        self
    }

    /// The scope with these inputs, which resolve to `Var::Input` in order.
    #[must_use]
    pub fn with_inputs(mut self, inputs: Vec<String>) -> Scope {
        self.inputs = inputs;
        self.inputs_declarable = true;
        self
    }

    /// The scope in which `t` names time, `Var::Time`.
    #[must_use]
    pub fn with_time(mut self) -> Scope {
        self.time = true;
        self
    }

    /// The scope in which `t` is an error with this message.
    #[must_use]
    pub(crate) fn rejecting_time(mut self, message: &'static str) -> Scope {
        self.time = false;
        self.time_rejection = message;
        self
    }

    /// The scope in which `dot` is an error with this message, and its argument is not lowered.
    #[must_use]
    pub(crate) fn rejecting_dot(mut self, message: &'static str) -> Scope {
        self.dot_rejection = Some(message);
        self
    }

    /// Marks a name whose declaration or binding failed, so that its uses add no further errors.
    pub fn poison(&mut self, name: String) {
        self.poisoned.insert(name);
    }

    /// Binds a `let`.
    pub fn bind(&mut self, name: String, value: Value) {
        self.lets.insert(name, value);
    }

    /// The value of a `let` binding bound so far.
    #[must_use]
    pub fn lookup_let(&self, name: &str) -> Option<&Value> {
        self.lets.get(name)
    }

    /// Records that an expression used a declared name.
    pub(super) fn mark_used(&self, name: &str) {
        if !self.used.borrow().contains(name) {
            self.used.borrow_mut().insert(name.to_owned());
        }
    }

    /// Whether any expression lowered so far used this declared name.
    pub(crate) fn is_used(&self, name: &str) -> bool {
        self.used.borrow().contains(name)
    }

    /// The number of coordinates.
    #[must_use]
    pub fn coordinate_count(&self) -> u16 {
        u16::try_from(self.coordinates.len()).unwrap_or(u16::MAX)
    }

    /// The message for `t` where time is not declared.
    pub(super) fn time_rejection(&self) -> &'static str {
        self.time_rejection
    }

    /// The message for `dot` where it is not allowed.
    pub(super) fn dot_rejection(&self) -> Option<&'static str> {
        self.dot_rejection
    }

    /// The variable a declared name stands for: a coordinate, a parameter, an input or the time.
    pub(crate) fn resolve(&self, name: &str) -> Option<Var> {
        if let Some(i) = self.coordinates.iter().position(|c| c == name) {
            return Some(Var::Coord(u16::try_from(i).ok()?));
        }
        if let Some(i) = self.parameters.iter().position(|p| p == name) {
            return Some(Var::Param(u16::try_from(i).ok()?));
        }
        if let Some(i) = self.inputs.iter().position(|u| u == name) {
            return Some(Var::Input(u16::try_from(i).ok()?));
        }
        (self.time && name == "t").then_some(Var::Time)
    }

    /// "unknown symbol `x`", with the closest name and every class of names in its own words.
    pub(super) fn unknown_message(&self, name: &str) -> String {
        let candidates = self
            .coordinates
            .iter()
            .chain(&self.inputs)
            .chain(&self.parameters)
            .chain(self.lets.keys())
            .map(String::as_str);
        let mut message = format!("unknown symbol `{name}`");
        let best = closest(name, candidates);
        let velocity = self.dot_rejection.is_none().then(|| velocity_of(name, &self.coordinates)).flatten();
        let constant = CONSTANTS.iter().find(|(c, _)| c.eq_ignore_ascii_case(name)).map(|(c, _)| *c);
        match (velocity, constant, best) {
            (Some(c), _, _) => message.push_str(&format!("; a velocity is written `dot({c})`")),
            (None, Some(c), _) => message.push_str(&format!("; did you mean the constant `{c}`?")),
            (None, None, Some(best)) => message.push_str(&format!("; did you mean `{best}`?")),
            (None, None, None) => {}
        }
        let primary = self.primary.plural();
        if self.coordinates.is_empty() {
            message.push_str(&format!(" (there are no {primary}"));
        } else {
            message.push_str(&format!(" ({primary} are {}", name_list(&self.coordinates)));
        }
        if !self.inputs.is_empty() {
            message.push_str(&format!("; inputs are {}", name_list(&self.inputs)));
        }
        if !self.parameters.is_empty() {
            message.push_str(&format!("; parameters are {}", name_list(&self.parameters)));
        }
        if !self.lets.is_empty() {
            let mut lets: Vec<&str> = self.lets.keys().map(String::as_str).collect();
            lets.sort_unstable();
            message.push_str(&format!("; bindings are {}", name_list(&lets)));
        }
        message.push(')');
        if velocity.is_none() && constant.is_none() && best.is_none() {
            // Most often a Rust item from around the macro, which it cannot see, or an input not declared.
            message.push_str(&format!(
                "; the macro cannot see Rust items around it: declare `{name}` in `parameters: [{name} = …]` or \
                 bind it with `let`"
            ));
            if self.inputs_declarable && self.inputs.is_empty() {
                message.push_str(&format!(", or, for an input, in `inputs: [{name}]`"));
            }
        }
        message
    }
}

/// The coordinate a name most likely means the velocity of, written the way other tools write velocities:
/// `theta_dot`, `thetadot`, `dtheta`, `dot_theta`, `theta_d`, `omega_theta` is not guessed.
fn velocity_of<'a>(name: &str, coordinates: &'a [String]) -> Option<&'a str> {
    let stripped = [
        name.strip_suffix("_dot"),
        name.strip_suffix("dot"),
        name.strip_suffix("_d"),
        name.strip_prefix("dot_"),
        name.strip_prefix("d_"),
        name.strip_prefix('d'),
        name.strip_suffix('d'),
    ];
    stripped.into_iter().flatten().find_map(|c| coordinates.iter().find(|k| *k == c)).map(String::as_str)
}

/// Warns about every parameter and `let` binding that no expression uses, at its name: a `damping` declared and
/// `dissipation:` forgotten compiles, but not silently. A parameter that is data for the Rust code around the
/// system (an initial radius, say) is kept quiet with `#[allow(unused)]` on it, which also goes on its field.
pub(crate) fn warn_unused<'a>(
    scope: &Scope,
    parameters: impl IntoIterator<Item = &'a super::ast::ParamDecl>,
    lets: impl IntoIterator<Item = &'a syn::Ident>,
    cx: &crate::ctxt::Ctxt,
) {
    let allowed = |attrs: &[syn::Attribute]| {
        attrs.iter().any(|a| {
            a.path().is_ident("allow")
                && a.parse_args_with(syn::punctuated::Punctuated::<syn::Path, syn::Token![,]>::parse_terminated)
                    .is_ok_and(|lints| lints.iter().any(|l| l.is_ident("unused") || l.is_ident("dead_code")))
        })
    };
    for decl in parameters {
        let p = &decl.name;
        if !allowed(&decl.attrs) && !scope.is_used(&p.to_string()) {
            cx.warn(
                p.span(),
                crate::ctxt::Warning::UnusedParameter,
                format!(
                    "parameter `{p}` is never used: no expression of the declaration reads it; use it or remove it"
                ),
            );
        }
    }
    for l in lets {
        if !scope.is_used(&l.to_string()) {
            cx.warn(
                l.span(),
                crate::ctxt::Warning::UnusedLet,
                format!("`let {l}` is never used: no later expression reads it; use it or remove it"),
            );
        }
    }
}
