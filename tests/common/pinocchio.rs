//! The Pinocchio reference data of `tests/data/pinocchio/<robot>.json`, read into nalgebra matrices.
//!
//! Include it with `#[path = "common/pinocchio.rs"] mod pinocchio;` and call [`load`]. The data is written by
//! `scripts/pinocchio-reference.py`; its JSON says what each field is, and `tests/robots/pinocchio_reference.rs` checks
//! that it is self-consistent. A malformed file is an `Err` naming the robot and the field, not a panic.

#![allow(dead_code, unreachable_pub)]

use nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use serde_json::Value;

/// The robots with recorded data, by the name of their directory under `robots/`.
pub const ROBOTS: [&str; 3] = ["panda", "ur5", "kinova"];

/// One robot's reference data.
pub struct Reference {
    pub robot: String,
    pub pinocchio_version: String,
    /// Degrees of freedom, one coordinate each (Pinocchio's own `nq` differs for continuous joints).
    pub nv: usize,
    /// The gravitational acceleration in the world, m/s².
    pub gravity: Vector3<f64>,
    pub joints: Vec<Joint>,
    pub states: Vec<State>,
}

/// One moving joint as the URDF states it, in coordinate order.
pub struct Joint {
    pub name: String,
    /// `revolute` or `continuous` (the committed robots have no prismatic joint).
    pub kind: String,
    pub parent: String,
    pub child: String,
    /// The axis in the child link's frame.
    pub axis: Vector3<f64>,
    /// Position limits (absent for a continuous joint in some files), effort and velocity limits, damping.
    pub lower: Option<f64>,
    pub upper: Option<f64>,
    pub effort: Option<f64>,
    pub velocity: Option<f64>,
    pub damping: Option<f64>,
}

/// Pinocchio's quantities at one state.
pub struct State {
    pub q: DVector<f64>,
    pub v: DVector<f64>,
    pub a: DVector<f64>,
    pub tau: DVector<f64>,
    pub m: DMatrix<f64>,
    pub c: DMatrix<f64>,
    pub c_christoffel: DMatrix<f64>,
    /// `dm_dq[k]` is ∂M/∂q_k.
    pub dm_dq: Vec<DMatrix<f64>>,
    pub g: DVector<f64>,
    /// RNEA(q, v, a).
    pub rnea: DVector<f64>,
    /// ABA(q, v, tau).
    pub aba: DVector<f64>,
    pub frames: Vec<Frame>,
}

/// A link frame at one state: its placement in the world and its Jacobian.
pub struct Frame {
    pub name: String,
    pub rotation: Matrix3<f64>,
    pub translation: Vector3<f64>,
    /// 6 × nv, LOCAL_WORLD_ALIGNED: rows 0-2 the linear velocity of the link origin, rows 3-5 the angular
    /// velocity, both in world axes.
    pub jacobian: DMatrix<f64>,
}

/// What is wrong with a reference file.
#[derive(Debug)]
pub struct DataError {
    pub file: String,
    pub field: String,
    pub problem: String,
}

impl std::fmt::Display for DataError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: field `{}`: {}", self.file, self.field, self.problem)
    }
}

impl std::error::Error for DataError {}

/// The reference data of `robot`, read from `tests/data/pinocchio/<robot>.json`.
pub fn load(robot: &str) -> Result<Reference, DataError> {
    let file = format!("{}/tests/data/pinocchio/{robot}.json", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&file).map_err(|e| error(&file, "", e.to_string()))?;
    let root: Value = serde_json::from_str(&text).map_err(|e| error(&file, "", e.to_string()))?;
    let cx = Cx { file: &file };
    let nv = cx.get(&root, "nv")?.as_u64().ok_or_else(|| error(&file, "nv", "not a count".into()))? as usize;
    let joints = cx
        .array(&root, "joints")?
        .iter()
        .map(|j| {
            Ok(Joint {
                name: cx.string(j, "name")?,
                kind: cx.string(j, "type")?,
                parent: cx.string(j, "parent")?,
                child: cx.string(j, "child")?,
                axis: cx.vector3(cx.get(j, "axis")?, "axis")?,
                lower: cx.optional(j, "lower")?,
                upper: cx.optional(j, "upper")?,
                effort: cx.optional(j, "effort")?,
                velocity: cx.optional(j, "velocity")?,
                damping: cx.optional(j, "damping")?,
            })
        })
        .collect::<Result<Vec<_>, DataError>>()?;
    let states = cx
        .array(&root, "states")?
        .iter()
        .map(|s| {
            let frames = cx
                .array(s, "frames")?
                .iter()
                .map(|f| {
                    Ok(Frame {
                        name: cx.string(f, "name")?,
                        rotation: Matrix3::from_iterator(
                            cx.matrix(cx.get(f, "rotation")?, "rotation", 3, 3)?.iter().copied(),
                        ),
                        translation: cx.vector3(cx.get(f, "translation")?, "translation")?,
                        jacobian: cx.matrix(cx.get(f, "jacobian")?, "jacobian", 6, nv)?,
                    })
                })
                .collect::<Result<Vec<_>, DataError>>()?;
            let dm_dq = cx
                .array(s, "dM_dq")?
                .iter()
                .map(|d| cx.matrix(d, "dM_dq", nv, nv))
                .collect::<Result<Vec<_>, DataError>>()?;
            Ok(State {
                q: cx.vector(s, "q", nv)?,
                v: cx.vector(s, "v", nv)?,
                a: cx.vector(s, "a", nv)?,
                tau: cx.vector(s, "tau", nv)?,
                m: cx.matrix(cx.get(s, "M")?, "M", nv, nv)?,
                c: cx.matrix(cx.get(s, "C")?, "C", nv, nv)?,
                c_christoffel: cx.matrix(cx.get(s, "C_christoffel")?, "C_christoffel", nv, nv)?,
                dm_dq,
                g: cx.vector(s, "g", nv)?,
                rnea: cx.vector(s, "rnea", nv)?,
                aba: cx.vector(s, "aba", nv)?,
                frames,
            })
        })
        .collect::<Result<Vec<_>, DataError>>()?;
    Ok(Reference {
        robot: cx.string(&root, "robot")?,
        pinocchio_version: cx.string(&root, "pinocchio_version")?,
        nv,
        gravity: cx.vector3(cx.get(&root, "gravity")?, "gravity")?,
        joints,
        states,
    })
}

fn error(file: &str, field: &str, problem: String) -> DataError {
    DataError { file: file.to_owned(), field: field.to_owned(), problem }
}

/// The file being read, for the errors.
struct Cx<'a> {
    file: &'a str,
}

impl Cx<'_> {
    fn get<'v>(&self, value: &'v Value, field: &str) -> Result<&'v Value, DataError> {
        value.get(field).ok_or_else(|| error(self.file, field, "missing".into()))
    }

    fn array<'v>(&self, value: &'v Value, field: &str) -> Result<&'v Vec<Value>, DataError> {
        self.get(value, field)?.as_array().ok_or_else(|| error(self.file, field, "not an array".into()))
    }

    fn string(&self, value: &Value, field: &str) -> Result<String, DataError> {
        let s = self.get(value, field)?.as_str();
        s.map(str::to_owned).ok_or_else(|| error(self.file, field, "not a string".into()))
    }

    fn optional(&self, value: &Value, field: &str) -> Result<Option<f64>, DataError> {
        match self.get(value, field)? {
            Value::Null => Ok(None),
            v => v.as_f64().map(Some).ok_or_else(|| error(self.file, field, "not a number".into())),
        }
    }

    fn numbers(&self, value: &Value, field: &str) -> Result<Vec<f64>, DataError> {
        let items = value.as_array().ok_or_else(|| error(self.file, field, "not an array".into()))?;
        items
            .iter()
            .map(|x| x.as_f64().ok_or_else(|| error(self.file, field, format!("`{x}` is not a number"))))
            .collect()
    }

    fn vector(&self, value: &Value, field: &str, n: usize) -> Result<DVector<f64>, DataError> {
        let x = self.numbers(self.get(value, field)?, field)?;
        if x.len() != n {
            return Err(error(self.file, field, format!("{} entries, expected {n}", x.len())));
        }
        Ok(DVector::from_vec(x))
    }

    fn vector3(&self, value: &Value, field: &str) -> Result<Vector3<f64>, DataError> {
        let x = self.numbers(value, field)?;
        if x.len() != 3 {
            return Err(error(self.file, field, format!("{} entries, expected 3", x.len())));
        }
        Ok(Vector3::new(x[0], x[1], x[2]))
    }

    /// A matrix written as a list of rows.
    fn matrix(&self, value: &Value, field: &str, rows: usize, cols: usize) -> Result<DMatrix<f64>, DataError> {
        let list = value.as_array().ok_or_else(|| error(self.file, field, "not an array of rows".into()))?;
        if list.len() != rows {
            return Err(error(self.file, field, format!("{} rows, expected {rows}", list.len())));
        }
        let mut m = DMatrix::zeros(rows, cols);
        for (i, row) in list.iter().enumerate() {
            let x = self.numbers(row, field)?;
            if x.len() != cols {
                return Err(error(self.file, field, format!("row {i} has {} entries, expected {cols}", x.len())));
            }
            for (j, value) in x.into_iter().enumerate() {
                m[(i, j)] = value;
            }
        }
        Ok(m)
    }
}
