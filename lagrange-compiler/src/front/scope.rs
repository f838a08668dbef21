//! The names visible to an expression while it is lowered, built from the declared name classes.
//!
//! Invariants: the primary class (coordinates of `lagrangian!`, states of `control_system!`) resolves to
//! [`Var::Coord`] in order, parameters to [`Var::Param`], inputs to [`Var::Input`], `t` to [`Var::Time`] only in a
//! scope that declares time; a `let` resolves to its lowered value once bound; messages name each class in its own
//! words ("states are …", "inputs are …").

use std::collections::{HashMap, HashSet};

use super::lower::Lowered;
use super::namespace::NameKind;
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
    /// The message for `t` in a scope without time.
    time_rejection: &'static str,
    /// The message for `dot` in a scope without time derivatives; `None` where `dot` is allowed.
    dot_rejection: Option<&'static str>,
    pub(super) lets: HashMap<String, Lowered>,
    /// Every `let` of the declaration, bound yet or not, to tell "used before its binding" from "unknown".
    pub(super) all_lets: HashSet<String>,
    /// Names whose declaration or binding failed: their uses are silent, the error was reported once.
    pub(super) poisoned: HashSet<String>,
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
            time_rejection: NO_TIME,
            dot_rejection: None,
            lets: HashMap::new(),
            all_lets: later_lets,
            poisoned: HashSet::new(),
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
    pub fn bind(&mut self, name: String, value: Lowered) {
        self.lets.insert(name, value);
    }

    /// The value of a `let` binding bound so far.
    #[must_use]
    pub fn lookup_let(&self, name: &str) -> Option<&Lowered> {
        self.lets.get(name)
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

    pub(super) fn resolve(&self, name: &str) -> Option<Var> {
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
        if let Some(best) = closest(name, candidates) {
            message.push_str(&format!("; did you mean `{best}`?"));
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
        message
    }
}
