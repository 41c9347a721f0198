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
    let file = || "the given allocation".to_string();
    let mut given: Vec<Vec<usize>> = vec![Vec::new(); model.parts.len()];
    for &(uav, parts) in assigned {
        for &name in parts {
            let p = model
                .parts
                .iter()
                .position(|x| x.name == name)
                .ok_or_else(|| AllocationError::AllocatedUnknownPart {
                    file: file(),
                    list: "an assignment",
                    part: name.to_string(),
                })?;
            let u = model
                .uavs
                .iter()
                .position(|x| x.name == uav)
                .ok_or_else(|| AllocationError::AllocatedUnknownUav {
                    file: file(),
                    part: name.to_string(),
                    uav: uav.to_string(),
                })?;
            given[p].push(u);
        }
    }
    let mut assignment = vec![usize::MAX; model.tasks.len()];
    for (part, uavs) in model.parts.iter().zip(&given) {
        if uavs.is_empty() {
            return Err(AllocationError::NotAllocated {
                file: file(),
                part: part.name.clone(),
            });
        }
        if uavs.len() != part.tasks.len() {
            return Err(AllocationError::UavCount {
                file: file(),
                part: part.name.clone(),
                weight: part.weight,
                needs: part.tasks.len(),
                given: uavs.len(),
            });
        }
        for (&t, &u) in part.tasks.iter().zip(uavs) {
            assignment[t] = u;
        }
    }
    Ok(Candidate {
        assignment,
        order: None,
    })
}
