//! The hand and forearm anatomy as data.
//!
//! A [`Model`] holds the 30 bones of the thesis's Table B.1 grouped into rigid bodies, the
//! hinge joints between those bodies, and the muscles of Appendix C as ordered control points
//! riding on bones. The muscle geometry is the thesis's endpoint-interpolating uniform cubic
//! B-spline ([`SplinePath`]). Bone meshes are OBJ files ([`Mesh`]); [`mass`] turns their
//! volumes into masses and inertias. There is no physics and no GPU code here.
//!
//! ```
//! let model = hand_model::thesis_model().unwrap();
//! assert_eq!(model.dof(), 16);
//! let m = &model.muscles[model.muscle("mla005k").unwrap()];
//! assert!((m.rest_length - 514.961).abs() < 0.05);
//! ```
#![deny(missing_docs)]

pub mod contact;
pub mod diagnostic;
mod embedded;
pub mod frame;
mod ids;
pub mod mass;
pub mod mesh;
pub mod mesh_query;
pub mod mirror;
mod model;
pub mod pose;
pub mod poses;
pub mod schema;
pub mod skin;
pub mod spline;
pub mod thesis_tables;

pub use diagnostic::{InputError, InputErrorKind};
pub use embedded::{
    HAND25_MODEL_LABEL, THESIS_MODEL_LABEL, hand25_model, hand25_model_yaml, load_meshes,
    load_skin, mesh_files, thesis_model, thesis_model_yaml,
};
pub use ids::{BodyId, BoneId, JointId, MuscleId};
pub use mesh::{Mesh, MeshError};
pub use mirror::{Mirror, Side};
pub use model::{
    Body, Bone, ControlPoint, Joint, MAX_COORDINATE_MM, MAX_PCSA_CM2, MIN_AXIS_ANGLE_DEG, Model,
    Muscle, MuscleGroup, Pulley, Share, within_bounds,
};
pub use skin::Skin;
pub use spline::SplinePath;
