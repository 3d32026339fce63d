//! The headless wgpu renderer of pose snapshots. Not built yet: see issue 4.
