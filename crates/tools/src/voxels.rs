//! A regular grid of sample points over a box, and boxes of it: where the skin's implicit
//! field is sampled.

use fast_surface_nets::ndshape::RuntimeShape;
use glam::{UVec3, Vec3};

/// Grid points `voxel` mm apart from `origin`, `dims` of them along each axis.
#[derive(Clone, Debug)]
pub struct Grid {
    /// The first grid point (mm).
    pub origin: Vec3,
    /// The spacing (mm).
    pub voxel: f32,
    /// Points along x, y and z.
    pub dims: UVec3,
}

/// The grid points from `lo` to `hi` (inclusive), in grid coordinates.
#[derive(Clone, Copy, Debug)]
pub struct Region {
    /// The lowest corner.
    pub lo: UVec3,
    /// The highest corner.
    pub hi: UVec3,
}

impl Grid {
    /// A grid over the box `lo`..`hi` widened by `margin` mm on every side.
    pub fn around(lo: Vec3, hi: Vec3, margin: f32, voxel: f32) -> Self {
        // An offset that is no round fraction of a voxel keeps grid points off flat faces.
        let origin = lo - Vec3::splat(margin + 0.371 * voxel);
        let dims = ((hi - lo + Vec3::splat(2.0 * margin)) / voxel)
            .ceil()
            .as_uvec3()
            + 2;
        Self {
            origin,
            voxel,
            dims,
        }
    }

    /// How many points the grid has.
    pub fn len(&self) -> usize {
        (self.dims.x * self.dims.y * self.dims.z) as usize
    }

    /// Whether the grid has no points.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The shape surface nets reads the samples in (x fastest).
    pub fn shape(&self) -> RuntimeShape<u32, 3> {
        RuntimeShape::<u32, 3>::new(self.dims.to_array())
    }

    /// The index of grid point `p`.
    pub fn index(&self, p: UVec3) -> usize {
        (p.x + self.dims.x * (p.y + self.dims.y * p.z)) as usize
    }

    /// Where grid point `p` lies (mm).
    pub fn point(&self, p: UVec3) -> Vec3 {
        self.origin + p.as_vec3() * self.voxel
    }

    /// The grid points within the box `lo`..`hi` widened by `margin` mm, clipped to the grid.
    pub fn region(&self, lo: Vec3, hi: Vec3, margin: f32) -> Region {
        let to_grid = |p: Vec3| ((p - self.origin) / self.voxel).max(Vec3::ZERO);
        let max = (self.dims - 1).as_vec3();
        Region {
            lo: to_grid(lo - Vec3::splat(margin))
                .floor()
                .min(max)
                .as_uvec3(),
            hi: to_grid(hi + Vec3::splat(margin)).ceil().min(max).as_uvec3(),
        }
    }
}

impl Region {
    /// Points along x, y and z.
    pub fn dims(&self) -> UVec3 {
        self.hi - self.lo + 1
    }

    /// How many points the region has.
    pub fn len(&self) -> usize {
        let d = self.dims();
        (d.x * d.y * d.z) as usize
    }

    /// Whether the region has no points.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The index within the region of grid point `p` (which must lie in it).
    pub fn local(&self, p: UVec3) -> usize {
        let d = self.dims();
        let q = p - self.lo;
        (q.x + d.x * (q.y + d.y * q.z)) as usize
    }

    /// Every grid point of the region, x fastest (the order of [`Region::local`]).
    pub fn points(&self) -> impl Iterator<Item = UVec3> + '_ {
        (self.lo.z..=self.hi.z).flat_map(move |z| {
            (self.lo.y..=self.hi.y)
                .flat_map(move |y| (self.lo.x..=self.hi.x).map(move |x| UVec3::new(x, y, z)))
        })
    }

    /// The part of `self` that also lies in `other`, if any.
    pub fn intersect(&self, other: &Region) -> Option<Region> {
        let lo = self.lo.max(other.lo);
        let hi = self.hi.min(other.hi);
        (lo.cmple(hi).all()).then_some(Region { lo, hi })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fast_surface_nets::ndshape::Shape;

    #[test]
    fn regions_index_their_points_in_order() {
        let grid = Grid::around(Vec3::ZERO, Vec3::splat(10.0), 2.0, 1.0);
        let r = grid.region(Vec3::splat(3.0), Vec3::splat(5.0), 0.0);
        for (k, p) in r.points().enumerate() {
            assert_eq!(r.local(p), k);
            let shape = grid.shape();
            assert_eq!(
                UVec3::from_array(shape.delinearize(grid.index(p) as u32)),
                p
            );
            let x = grid.point(p);
            assert!(x.cmpge(Vec3::splat(2.0)).all() && x.cmple(Vec3::splat(6.0)).all());
        }
        assert_eq!(r.points().count(), r.len());
        let far = grid.region(Vec3::splat(100.0), Vec3::splat(200.0), 0.0);
        assert_eq!(far.hi, grid.dims - 1);
    }
}
