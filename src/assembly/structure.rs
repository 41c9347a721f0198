//! The structure as the geometry and physics stages see it: one convex (or compound) parry3d
//! shape per part at its final world pose, with its mass, friction and size.
//!
//! Poses come from the scene in f64 nalgebra; parry3d and rapier3d use f32 glam types, and the
//! conversion happens here, once.

use super::contact_shape::contact_shape;
use super::error::{AssemblyError, AssemblyLimit, AssemblyPhase, ShapeProblem};
use crate::scene::{AssemblySettings, Ground, PartShape, Scene, Unbuilt, decompose, hull};
use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use parry3d::bounding_volume::Aabb;
use parry3d::mass_properties::MassProperties;
use parry3d::math::{Pose, Vector};
use parry3d::shape::SharedShape;
use std::time::Instant;

/// One part ready for contact queries and simulation.
#[derive(Clone)]
pub struct Body {
    pub name: String,
    /// The shape in its own frame; `pose` places it in the world.
    pub shape: SharedShape,
    /// The shape the physics engine simulates (see [`contact_shape`]).
    pub sim_shape: SharedShape,
    pub pose: Pose,
    /// Mass, centre of mass and inertia of `shape` with `mass`.
    pub mass_properties: MassProperties,
    pub friction: f32,
    /// Half the diagonal of its bounding box: the length its tolerances scale with.
    pub size: f64,
    pub aabb: Aabb,
}

/// The parts of a scene plus what the planner needs to know about the world around them.
#[derive(Clone)]
pub struct Structure {
    pub bodies: Vec<Body>,
    pub ground: Ground,
    pub gravity: f64,
    pub settings: AssemblySettings,
    /// The median part size: the physics engine's length unit.
    pub length_unit: f64,
}

impl Structure {
    /// Builds every part's shape; a mesh whose hull cannot be built is an error naming it.
    /// Poses (and the ground's height) are taken relative to the centre of the parts'
    /// positions, on all three axes, so that a structure placed at site coordinates far from
    /// the origin keeps f32 precision in the physics engine.
    /// Building stops with [`AssemblyError::Limit`] once `deadline` has passed.
    pub fn from_scene(scene: &Scene, deadline: Instant) -> Result<Structure, AssemblyError> {
        let mut bodies = Vec::with_capacity(scene.parts.len());
        let sum = scene
            .parts
            .iter()
            .fold(Vector3::zeros(), |s, p| s + p.pose.translation.vector);
        let centre = sum / scene.parts.len().max(1) as f64;
        let to_local = Isometry3::translation(-centre.x, -centre.y, -centre.z);
        for (index, part) in scene.parts.iter().enumerate() {
            if Instant::now() > deadline {
                return Err(AssemblyError::Limit {
                    checks: 0,
                    limit: AssemblyLimit::Time {
                        seconds: scene.assembly.time_limit,
                        phase: AssemblyPhase::Shapes,
                    },
                });
            }
            let bad = |problem: ShapeProblem| {
                let error = AssemblyError::Shape {
                    part: part.name.clone(),
                    problem,
                };
                located(scene, index, "aerie::assembly::shape", error)
            };
            // Hulls come with their mass properties at unit density, from the hull's own
            // triangles: parry3d's for a `ConvexPolyhedron` are wrong for dense hulls (6% off
            // for 10,000 points on a sphere, 0 from about 16,000).
            let mut unit = None;
            let (shape, local) = match &part.shape {
                PartShape::Box(s) => (
                    SharedShape::cuboid(s.x as f32 / 2.0, s.y as f32 / 2.0, s.z as f32 / 2.0),
                    Isometry3::identity(),
                ),
                // parry's cylinders stand along y; ours along z.
                PartShape::Cylinder { radius, height } => (
                    SharedShape::cylinder(*height as f32 / 2.0, *radius as f32),
                    Isometry3::from_parts(
                        Vector3::zeros().into(),
                        UnitQuaternion::from_euler_angles(std::f64::consts::FRAC_PI_2, 0.0, 0.0),
                    ),
                ),
                PartShape::Hull(points) => {
                    let pts = points.iter().map(|p| to_vec(&p.coords)).collect();
                    let (shape, props) =
                        hull(pts).ok_or_else(|| bad(ShapeProblem::DegeneratePoints))?;
                    unit = Some(props);
                    (shape, Isometry3::identity())
                }
                PartShape::Mesh {
                    mesh,
                    decompose: split,
                } => {
                    let pts: Vec<Vector> =
                        mesh.vertices.iter().map(|p| to_vec(&p.coords)).collect();
                    let shape = if *split {
                        decompose(&pts, &mesh.triangles, deadline).map_err(|e| match e {
                            Unbuilt::Late => AssemblyError::Limit {
                                checks: 0,
                                limit: AssemblyLimit::Time {
                                    seconds: scene.assembly.time_limit,
                                    phase: AssemblyPhase::Decompose {
                                        part: part.name.clone(),
                                        file: mesh.file.as_ref().map(|f| f.display().to_string()),
                                        triangles: mesh.triangles.len(),
                                    },
                                },
                            },
                            Unbuilt::Empty => bad(ShapeProblem::NoConvexPiece),
                        })?
                    } else {
                        let (shape, props) =
                            hull(pts).ok_or_else(|| bad(ShapeProblem::DegenerateMesh))?;
                        unit = Some(props);
                        shape
                    };
                    (shape, Isometry3::identity())
                }
            };
            let pose = to_pose(&(to_local * part.pose * local));
            let unit = unit.unwrap_or_else(|| shape.mass_properties(1.0));
            let volume = unit.mass() as f64;
            if !(volume.is_finite() && volume > 0.0) {
                return Err(bad(ShapeProblem::NoVolume));
            }
            let mass = part.mass;
            let mass_properties = MassProperties::with_inertia_matrix(
                unit.local_com,
                mass as f32,
                unit.reconstruct_inertia_matrix() * (mass / volume) as f32,
            );
            let aabb = shape.compute_aabb(&pose);
            let size = (aabb.half_extents().length() as f64).max(1e-4);
            bodies.push(Body {
                name: part.name.clone(),
                sim_shape: contact_shape(&shape),
                shape,
                pose,
                mass_properties,
                friction: part.friction as f32,
                size,
                aabb,
            });
        }
        let mut sizes: Vec<f64> = bodies.iter().map(|b| b.size).collect();
        sizes.sort_by(f64::total_cmp);
        let length_unit = sizes.get(sizes.len() / 2).copied().unwrap_or(1.0);
        Ok(Structure {
            bodies,
            ground: Ground {
                height: scene.ground.height - centre.z,
                ..scene.ground
            },
            gravity: scene.gravity,
            settings: scene.assembly.clone(),
            length_unit,
        })
    }

    pub fn len(&self) -> usize {
        self.bodies.len()
    }

    pub fn names(&self, parts: impl IntoIterator<Item = usize>) -> Vec<String> {
        parts
            .into_iter()
            .map(|i| self.bodies[i].name.clone())
            .collect()
    }
}

/// `error` at part `index`'s place in the scene's text, when it has one.
pub(crate) fn located(
    scene: &Scene,
    index: usize,
    code: &'static str,
    error: AssemblyError,
) -> AssemblyError {
    match scene.part_input_error(index, code, error.to_string()) {
        Some(at) => AssemblyError::Input(Box::new(at)),
        None => error,
    }
}

/// A nalgebra f64 vector as the f32 glam vector of parry3d/rapier3d.
pub(super) fn to_vec(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x as f32, v.y as f32, v.z as f32)
}

/// nalgebra f64 isometry to the f32 glam pose of parry3d/rapier3d.
pub fn to_pose(iso: &Isometry3<f64>) -> Pose {
    let q = iso.rotation.cast::<f32>();
    let rotation = parry3d::math::Rot3::from(q);
    Pose::from_parts(to_vec(&iso.translation.vector), rotation)
}
