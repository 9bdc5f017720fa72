//! The orthographic camera: a view direction from azimuth and elevation, fitted to a bounding box.
//!
//! Conventions. The world's up axis is [`UpAxis`] (+Y by default, as in most mesh files; +Z for
//! CAD and scientific data). With up = +Y, the direction from the scene towards the eye is
//! `d = (cos el · sin az, sin el, cos el · cos az)`: azimuth 0, elevation 0 looks along −Z (the
//! eye on the +Z axis), azimuth 90° puts the eye on +X, elevation 90° looks straight down. With
//! up = +Z the formula is rotated by 90° about X, `d = (cos el · sin az, −cos el · cos az, sin el)`:
//! azimuth 0 puts the eye on −Y (the front view of CAD), azimuth 90° on +X.
//!
//! Screen coordinates: `x` to the right, `y` downwards, in pixels of the viewport, with pixel
//! `(i, j)` covering `[i, i + 1) × [j, j + 1)`; `depth` grows towards the eye (larger = nearer).
//!
//! Fit: the eight corners of the bounding box are projected on the camera's right and up axes;
//! the scale (pixels per world unit) is `(1 − 2·margin) · min(W / extent_x, H / extent_y)` and the
//! box's projected centre goes to the viewport's centre. So a box seen along one of its axes fills
//! `(1 − 2·margin)` of the viewport's smaller side.

use glam::DVec3;

/// Which world axis points up on screen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum UpAxis {
    /// +Y up (default; most mesh files).
    #[default]
    Y,
    /// +Z up (CAD and scientific data).
    Z,
}

/// An orthographic camera mapping world points to viewport pixels and depth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// Unit vector from the scene towards the eye.
    pub forward: DVec3,
    /// Unit screen-right vector in world space.
    pub right: DVec3,
    /// Unit screen-up vector in world space.
    pub up: DVec3,
    /// World point shown at the viewport's centre.
    pub centre: DVec3,
    /// Pixels per world unit.
    pub scale: f64,
    /// Viewport width in pixels.
    pub width: f64,
    /// Viewport height in pixels.
    pub height: f64,
}

impl Camera {
    /// The unit direction from the scene towards the eye for the given view, in degrees.
    pub fn eye_direction(azimuth_deg: f64, elevation_deg: f64, up: UpAxis) -> DVec3 {
        let (az, el) = (azimuth_deg.to_radians(), elevation_deg.to_radians());
        let (x, y, z) = (el.cos() * az.sin(), el.sin(), el.cos() * az.cos());
        match up {
            UpAxis::Y => DVec3::new(x, y, z),
            // Rotation by 90° about X: (x, y, z) → (x, −z, y).
            UpAxis::Z => DVec3::new(x, -z, y),
        }
    }

    /// A camera looking from `(azimuth_deg, elevation_deg)` at the box `(lo, hi)`, fitted to a
    /// `(width, height)` viewport with `margin` (fraction of each side left empty, e.g. 0.05).
    pub fn fit(
        (lo, hi): (DVec3, DVec3),
        azimuth_deg: f64,
        elevation_deg: f64,
        up_axis: UpAxis,
        (width, height): (f64, f64),
        margin: f64,
    ) -> Camera {
        let forward = Camera::eye_direction(azimuth_deg, elevation_deg, up_axis);
        let world_up = match up_axis {
            UpAxis::Y => DVec3::Y,
            UpAxis::Z => DVec3::Z,
        };
        // Near the poles the world's up is parallel to the view; use the azimuth's horizontal
        // direction (pointing away from the eye) as the screen's up instead.
        let mut right = world_up.cross(forward);
        if right.length() < 1e-9 {
            let away = Camera::eye_direction(azimuth_deg, 0.0, up_axis);
            right = (-away * elevation_deg.signum()).cross(forward);
        }
        let right = right.normalize();
        let up = forward.cross(right).normalize();
        let mut min = [f64::INFINITY; 2];
        let mut max = [f64::NEG_INFINITY; 2];
        for k in 0..8 {
            let c = DVec3::new(
                if k & 1 == 0 { lo.x } else { hi.x },
                if k & 2 == 0 { lo.y } else { hi.y },
                if k & 4 == 0 { lo.z } else { hi.z },
            );
            let p = [c.dot(right), c.dot(up)];
            for a in 0..2 {
                min[a] = min[a].min(p[a]);
                max[a] = max[a].max(p[a]);
            }
        }
        let ex = (max[0] - min[0]).max(1e-300);
        let ey = (max[1] - min[1]).max(1e-300);
        let fill = (1.0 - 2.0 * margin).max(0.01);
        let mut scale = fill * (width / ex).min(height / ey);
        if !scale.is_finite() || scale <= 0.0 {
            scale = 1.0;
        }
        let mid = (lo + hi) * 0.5;
        let cx = 0.5 * (min[0] + max[0]);
        let cy = 0.5 * (min[1] + max[1]);
        // The centre: the box's centre moved within the view plane to the projected centre.
        let centre = mid + right * (cx - mid.dot(right)) + up * (cy - mid.dot(up));
        Camera {
            forward,
            right,
            up,
            centre,
            scale,
            width,
            height,
        }
    }

    /// The same camera for a viewport `factor` times larger in each direction (supersampling).
    pub fn scaled(&self, factor: f64) -> Camera {
        Camera {
            scale: self.scale * factor,
            width: self.width * factor,
            height: self.height * factor,
            ..*self
        }
    }

    /// Screen position `(x, y)` in pixels and depth (world units, larger = nearer the eye).
    pub fn project(&self, p: DVec3) -> [f64; 3] {
        let d = p - self.centre;
        [
            0.5 * self.width + self.scale * d.dot(self.right),
            0.5 * self.height - self.scale * d.dot(self.up),
            d.dot(self.forward),
        ]
    }
}
