//! Plans given from Python: a `SolveResult`, a `trlb-plan/1` JSON text, a sequence of
//! `(object, x, y, theta[, kind])` tuples, or the `(k, 5)` array of `SolveResult.actions_array`.

use numpy::{AllowTypeChange, PyArrayLikeDyn, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyString;
use trlb::{Action, ActionKind, Instance, Pose};
use trlb_io::IoError;

use crate::bad_input;
use crate::instance::type_name;
use crate::result::PySolveResult;

/// One action as written from Python: object id, target pose, kind (`None`: inferred).
struct RawAction {
    id: u64,
    to: [f64; 3],
    kind: Option<ActionKind>,
}

/// The actions of `plan` on `inst`, ids resolved to indices. Nothing is replayed: validity is
/// `trlb.check`'s business. Errors (ValueError) name the action index, with the messages of
/// plan files (`action 3: unknown object id 9`, ...).
pub fn actions_from(inst: &Instance, plan: &Bound<'_, PyAny>) -> PyResult<Vec<Action>> {
    if let Ok(result) = plan.cast::<PySolveResult>() {
        let result = result.get();
        let Some(p) = &result.outcome.plan else {
            return Err(PyValueError::new_err(format!(
                "the result holds no plan: {}",
                result.outcome.status.describe()
            )));
        };
        // Through ids, so a result also applies to an equal instance loaded separately.
        let raw: Vec<RawAction> = p
            .actions
            .iter()
            .map(|a| RawAction {
                id: result.instance.objects()[a.object].id,
                to: [a.to.x, a.to.y, a.to.theta],
                kind: Some(a.kind),
            })
            .collect();
        return resolve(inst, raw);
    }
    if let Ok(text) = plan.cast::<PyString>() {
        return trlb_io::plan_from_json(inst, &text.to_cow()?).map_err(bad_input);
    }
    if let Ok(arr) = plan.extract::<PyArrayLikeDyn<'_, f64, AllowTypeChange>>()
        && plan.hasattr("__array_interface__")?
    {
        return resolve(inst, from_array(&arr)?);
    }
    let items: Vec<Bound<'_, PyAny>> = plan.extract().map_err(|_| {
        PyValueError::new_err(format!(
            "a plan must be a SolveResult, a trlb-plan/1 JSON string or a sequence of (object, x, y, theta[, kind]), got {}",
            type_name(plan)
        ))
    })?;
    let raw = items
        .iter()
        .enumerate()
        .map(|(k, item)| from_tuple(k, item))
        .collect::<PyResult<Vec<_>>>()?;
    resolve(inst, raw)
}

/// Rows `[object, x, y, theta, buffer]` (buffer 1 or 0) or `[object, x, y, theta]`.
fn from_array(arr: &PyArrayLikeDyn<'_, f64, AllowTypeChange>) -> PyResult<Vec<RawAction>> {
    let shape = arr.shape().to_vec();
    if shape.len() != 2 || !(shape[1] == 4 || shape[1] == 5) {
        return Err(PyValueError::new_err(format!(
            "a plan array must have shape (k, 5) (object, x, y, theta, buffer) or (k, 4), got {shape:?}"
        )));
    }
    let view = arr.as_array();
    view.outer_iter()
        .enumerate()
        .map(|(k, r)| {
            let id = r[0];
            if !(id >= 0.0 && id.fract() == 0.0 && id < 2f64.powi(53)) {
                return Err(PyValueError::new_err(format!(
                    "action {k}: object id must be a non-negative integer, got {id}"
                )));
            }
            let kind = match r.get(4) {
                None => None,
                Some(&1.0) => Some(ActionKind::Buffer),
                Some(&0.0) => Some(ActionKind::Goal),
                Some(&2.0) => Some(ActionKind::Handover),
                Some(&b) => {
                    return Err(PyValueError::new_err(format!(
                        "action {k}: the buffer column must be 1 (buffer), 0 (goal) or 2 (handover), got {b}"
                    )));
                }
            };
            Ok(RawAction {
                id: id as u64,
                to: [r[1], r[2], r[3]],
                kind,
            })
        })
        .collect()
}

/// `(object, x, y, theta)` or `(object, x, y, theta, "goal" | "buffer")`.
fn from_tuple(k: usize, item: &Bound<'_, PyAny>) -> PyResult<RawAction> {
    let shape_err = || {
        PyValueError::new_err(format!(
            "action {k}: expected (object, x, y, theta[, kind]), got {}",
            item.repr()
                .map(|r| r.to_string())
                .unwrap_or_else(|_| type_name(item))
        ))
    };
    let fields: Vec<Bound<'_, PyAny>> = item.extract().map_err(|_| shape_err())?;
    if !(fields.len() == 4 || fields.len() == 5) {
        return Err(shape_err());
    }
    let id: u64 = fields[0].extract().map_err(|_| {
        PyValueError::new_err(format!(
            "action {k}: object id must be a non-negative integer, got {}",
            type_name(&fields[0])
        ))
    })?;
    let mut to = [0.0; 3];
    for i in 0..3 {
        to[i] = fields[i + 1].extract().map_err(|_| {
            bad_input(IoError::NonFinite {
                file: None,
                action: k,
                msg: format!("element {i} is {}", type_name(&fields[i + 1])),
            })
        })?;
    }
    let kind = match fields.get(4) {
        None => None,
        Some(v) if v.is_none() => None,
        Some(v) => match v.extract::<String>().ok().as_deref() {
            Some("goal") => Some(ActionKind::Goal),
            Some("buffer") => Some(ActionKind::Buffer),
            Some("handover") => Some(ActionKind::Handover),
            _ => {
                return Err(PyValueError::new_err(format!(
                    "action {k}: \"kind\" must be \"goal\", \"buffer\" or \"handover\", got {}",
                    v.repr().map(|r| r.to_string()).unwrap_or_else(|_| type_name(v))
                )));
            }
        },
    };
    Ok(RawAction { id, to, kind })
}

/// Ids to indices, poses checked finite, missing kinds inferred (goal when the pose is the
/// object's goal within the workspace tolerance), as `trlb_io::plan_from_json` does.
fn resolve(inst: &Instance, raw: Vec<RawAction>) -> PyResult<Vec<Action>> {
    let tol = inst.workspace().tolerance();
    raw.into_iter()
        .enumerate()
        .map(|(k, r)| {
            let object = inst.index_of(r.id).ok_or_else(|| {
                bad_input(IoError::UnknownObject {
                    file: None,
                    action: k,
                    id: r.id,
                })
            })?;
            if let Some(i) = r.to.iter().position(|x| !x.is_finite()) {
                return Err(bad_input(IoError::NonFinite {
                    file: None,
                    action: k,
                    msg: format!("element {i} is {}", r.to[i]),
                }));
            }
            let to = Pose::new(r.to[0], r.to[1], r.to[2]);
            let kind = r.kind.unwrap_or_else(|| {
                if to.approx_eq(&inst.objects()[object].goal, tol) {
                    ActionKind::Goal
                } else {
                    ActionKind::Buffer
                }
            });
            Ok(Action { object, to, kind })
        })
        .collect()
}
