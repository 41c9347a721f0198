//! The paper's own allocation for its example mission (Listing 4's `assigned` facts), as data
//! that can be scored against the arcas11 scene like any other allocation.

use super::{AllocationError, Candidate, Model};

/// Listing 4's `(assigned PART UAV)` facts, per UAV in the listing's order. Box001 is carried
/// by uav1 and uav4, Box002 by uav2 and uav3, Box003 by uav1 and uav3.
pub const ARCAS11: [(&str, &[&str]); 4] = [
    ("uav1", &["Box003", "Box004", "Box001", "Box008"]),
    ("uav2", &["Box002", "Box007", "Box011"]),
    ("uav3", &["Box006", "Box009", "Box003", "Box002"]),
    ("uav4", &["Box010", "Box005", "Box001"]),
];

/// The candidate of a list of `(UAV, parts)` assignments such as [`ARCAS11`], in the model's
/// indices: each part must get exactly as many UAVs as it has tasks.
pub fn candidate(
    model: &Model,
    assigned: &[(&str, &[&str])],
) -> Result<Candidate, AllocationError> {
    let mismatch = |message: String| AllocationError::Mismatch {
        file: "assigned facts".into(),
        message,
    };
    let mut assignment = vec![usize::MAX; model.tasks.len()];
    for &(uav, parts) in assigned {
        let u = model
            .uavs
            .iter()
            .position(|x| x.name == uav)
            .ok_or_else(|| mismatch(format!("UAV `{uav}` is not in the scene")))?;
        for &name in parts {
            let p = model
                .parts
                .iter()
                .position(|x| x.name == name)
                .ok_or_else(|| mismatch(format!("part `{name}` is not in the scene")))?;
            let slot = model.parts[p]
                .tasks
                .iter()
                .find(|&&t| assignment[t] == usize::MAX)
                .ok_or_else(|| mismatch(format!("part `{name}` is assigned too many UAVs")))?;
            assignment[*slot] = u;
        }
    }
    if let Some(t) = assignment.iter().position(|&u| u == usize::MAX) {
        let part = &model.parts[model.tasks[t].part].name;
        return Err(mismatch(format!("part `{part}` is assigned too few UAVs")));
    }
    Ok(Candidate {
        assignment,
        order: None,
    })
}
