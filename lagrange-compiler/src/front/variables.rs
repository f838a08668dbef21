//! The one table of a declaration's variables: for every variable of the symbolic engine its name as the user wrote
//! it (`th1`, `dot(th1)`), its LaTeX (`\theta_{1}`, `\dot{\theta}_{1}`), and the base name of the local that
//! generated code loads it into (`th1`, `dot_th1`), built once per expansion and read by every printer and
//! emitter.
//!
//! Invariants: every name is computed once, when the table is made (printing looks names up for every factor of
//! every term); a variable the table does not know (an index past the declared names) gets a numbered fallback
//! rather than a panic.

use std::borrow::Cow;

use crate::symbolic::latex::{dotted, identifier};
use crate::symbolic::{LatexNames, Names, Var};

/// The names of one declaration's variables.
#[derive(Clone, Debug, Default)]
pub(crate) struct Variables {
    coordinates: Vec<Entry>,
    velocities: Vec<Entry>,
    accelerations: Vec<Entry>,
    forces: Vec<Entry>,
    parameters: Vec<Entry>,
    inputs: Vec<Entry>,
}

/// One variable's names.
#[derive(Clone, Debug)]
struct Entry {
    text: String,
    latex: String,
    local: String,
}

impl Variables {
    /// The table of a declaration with these coordinates (or states), parameters and inputs, in declaration order.
    pub(crate) fn new(coordinates: &[String], parameters: &[String], inputs: &[String]) -> Variables {
        let plain = |name: &String| Entry { text: name.clone(), latex: identifier(name), local: name.clone() };
        Variables {
            coordinates: coordinates.iter().map(plain).collect(),
            velocities: coordinates
                .iter()
                .map(|c| Entry { text: format!("dot({c})"), latex: dotted(c), local: format!("dot_{c}") })
                .collect(),
            accelerations: coordinates
                .iter()
                .map(|c| Entry {
                    text: format!("ddot({c})"),
                    latex: dotted(c).replacen("\\dot", "\\ddot", 1),
                    local: format!("ddot_{c}"),
                })
                .collect(),
            forces: coordinates
                .iter()
                .map(|c| Entry {
                    text: format!("tau_{c}"),
                    latex: format!("\\tau_{{{}}}", identifier(c)),
                    local: format!("tau_{c}"),
                })
                .collect(),
            parameters: parameters.iter().map(plain).collect(),
            inputs: inputs.iter().map(plain).collect(),
        }
    }

    /// The table of a system whose velocities are not the coordinates' derivatives (a floating base's twist): its
    /// configuration coordinates, its velocities and its inputs, each named as given; accelerations and forces are
    /// named after the velocities.
    pub(crate) fn with_velocities(coordinates: &[String], velocities: &[String], inputs: &[String]) -> Variables {
        let plain = |name: &String| Entry { text: name.clone(), latex: identifier(name), local: name.clone() };
        let mut table = Variables::new(velocities, &[], inputs);
        table.coordinates = coordinates.iter().map(plain).collect();
        // A scalar joint's coordinate and velocity share its name; their locals must not.
        table.velocities = velocities
            .iter()
            .map(|v| Entry { text: v.clone(), latex: identifier(v), local: format!("v_{v}") })
            .collect();
        table
    }

    fn entry(&self, v: Var) -> Option<&Entry> {
        let (list, i) = match v {
            Var::Coord(i) => (&self.coordinates, i),
            Var::Vel(i) => (&self.velocities, i),
            Var::Acc(i) => (&self.accelerations, i),
            Var::Force(i) => (&self.forces, i),
            Var::Param(i) => (&self.parameters, i),
            Var::Input(i) => (&self.inputs, i),
            Var::Time => return None,
        };
        list.get(usize::from(i))
    }

    /// The base name of the generated local a variable is loaded into.
    pub(crate) fn local(&self, v: Var) -> String {
        match (v, self.entry(v)) {
            (_, Some(e)) => e.local.clone(),
            (Var::Time, None) => "time".to_owned(),
            (v, None) => ().name(v),
        }
    }

    /// The names of the coordinates (or states), in order.
    pub(crate) fn coordinates(&self) -> impl Iterator<Item = &str> {
        self.coordinates.iter().map(|e| e.text.as_str())
    }

    /// The names of the phase-space state's components: the coordinates, then their velocities.
    pub(crate) fn states(&self) -> Vec<String> {
        self.coordinates.iter().chain(&self.velocities).map(|e| e.text.clone()).collect()
    }

    /// The names of the inputs, in order.
    pub(crate) fn inputs(&self) -> Vec<String> {
        self.inputs.iter().map(|e| e.text.clone()).collect()
    }
}

impl Names for Variables {
    fn name(&self, v: Var) -> String {
        self.entry(v).map_or_else(|| ().name(v), |e| e.text.clone())
    }

    fn name_cow(&self, v: Var) -> Cow<'_, str> {
        self.entry(v).map_or_else(|| Cow::Owned(().name(v)), |e| Cow::Borrowed(e.text.as_str()))
    }
}

impl LatexNames for Variables {
    fn latex(&self, v: Var) -> String {
        self.entry(v).map_or_else(|| ().latex(v), |e| e.latex.clone())
    }

    fn latex_cow(&self, v: Var) -> Cow<'_, str> {
        self.entry(v).map_or_else(|| Cow::Owned(().latex(v)), |e| Cow::Borrowed(e.latex.as_str()))
    }
}
