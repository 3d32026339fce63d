//! Typed indices into a [`Model`](crate::Model)'s bones, bodies, joints and muscles, so that a
//! function taking a muscle and a joint cannot be called with the two swapped.

use std::fmt;

macro_rules! model_index {
    ($(#[$doc:meta])* $name:ident) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub struct $name(usize);

        impl $name {
            /// The id of the `index`-th entry, in model order.
            pub const fn new(index: usize) -> Self {
                Self(index)
            }

            /// Its position in model order, for indexing a per-entry vector.
            pub const fn index(self) -> usize {
                self.0
            }

            /// Every id of a list of `count` entries, in model order.
            pub fn all(count: usize) -> impl DoubleEndedIterator<Item = Self> + ExactSizeIterator {
                (0..count).map(Self)
            }
        }

        impl fmt::Display for $name {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                self.0.fmt(f)
            }
        }
    };
}

model_index!(
    /// A bone: its place in [`Model::bones`](crate::Model::bones).
    BoneId
);
model_index!(
    /// A rigid body: its place in [`Model::bodies`](crate::Model::bodies) (0 is the fixed root).
    BodyId
);
model_index!(
    /// A hinge: its place in [`Model::joints`](crate::Model::joints)'s order (bodies in order,
    /// each body's joints parent-side first), which is also the order of every per-joint list
    /// (angles, targets, telemetry columns).
    JointId
);
model_index!(
    /// A muscle: its place in [`Model::muscles`](crate::Model::muscles).
    MuscleId
);

macro_rules! index_by_id {
    ($id:ty => $item:ty) => {
        impl std::ops::Index<$id> for Vec<$item> {
            type Output = $item;
            fn index(&self, id: $id) -> &$item {
                &self[id.index()]
            }
        }
        impl std::ops::IndexMut<$id> for Vec<$item> {
            fn index_mut(&mut self, id: $id) -> &mut $item {
                &mut self[id.index()]
            }
        }
    };
}

index_by_id!(BoneId => crate::Bone);
index_by_id!(BodyId => crate::Body);
index_by_id!(MuscleId => crate::Muscle);
