//! The camera: where the eye is, how wide it sees, and how a world point becomes a canvas dot.
//!
//! Angles follow the usual turntable convention. The *azimuth* is the direction of the eye seen
//! from the target, measured in the xy plane from world +x towards +y; the *elevation* is the
//! eye's angle above the xy plane. Screen right is always horizontal in the world, so world z
//! stays screen-up whenever the elevation is below 90°.

use nalgebra::{Point2, Point3, Vector2, Vector3};

/// How the camera maps depth: parallel rays or rays through one eye point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum ProjectionKind {
    /// Parallel projection: sizes do not change with depth (the paper's drawings).
    #[default]
    Orthographic,
    /// Central projection from an eye `eye_distance_mm` in front of the target.
    Perspective,
}

impl ProjectionKind {
    /// The other kind.
    #[must_use]
    pub const fn toggled(self) -> Self {
        match self {
            Self::Orthographic => Self::Perspective,
            Self::Perspective => Self::Orthographic,
        }
    }

    /// Lower-case name for status lines: "orthographic" or "perspective".
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::Orthographic => "orthographic",
            Self::Perspective => "perspective",
        }
    }
}

/// Named viewing directions, as (azimuth, elevation) in degrees.
///
/// | preset | azimuth | elevation | the eye sits at | screen right | screen up |
/// |---|---|---|---|---|---|
/// | `Front` | −90° | 0° | −y, looking along +y | +x | +z |
/// | `Side` | 0° | 0° | +x, looking along −x | +y | +z |
/// | `Top` | −90° | 90° | +z, looking down | +x | +y |
/// | `Phi30` | −30° | 30° | +x, a little −y, raised 30° | mostly +y | mostly +z |
/// | `Phi60` | −30° | 60° | the same, raised 60° | mostly +y | |
///
/// `Top` is `Front` tilted up to the zenith, so switching between them never flips the picture.
/// The φ presets take the paper's viewing angle (Fig. 2.2's PUMA560 at φ = 30° and 60°) as the
/// elevation. Their azimuth of −30° was chosen for the paper's cell: the bases stand on the y axis
/// (0, ±750, 0) and the arms reach towards +x at θ1 = 0, so a view from +x, turned 30° towards −y,
/// shows both robots side by side, robot 1 (−y) on the left, and the arms' depth without one
/// robot hiding the other.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ViewPreset {
    /// From −y towards the origin: world x right, z up.
    Front,
    /// From +x towards the origin: world y right, z up.
    Side,
    /// Straight down: world x right, y up.
    Top,
    /// The paper's φ = 30° view.
    Phi30,
    /// The paper's φ = 60° view.
    Phi60,
}

impl ViewPreset {
    /// Every preset, in the order a key binding would cycle through them.
    pub const ALL: [Self; 5] = [Self::Front, Self::Side, Self::Top, Self::Phi30, Self::Phi60];

    /// Lower-case name used in files and on the command line.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::Front => "front",
            Self::Side => "side",
            Self::Top => "top",
            Self::Phi30 => "phi30",
            Self::Phi60 => "phi60",
        }
    }

    /// The preset with this [`name`](Self::name), ignoring ASCII case and surrounding spaces.
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        let name = name.trim();
        Self::ALL
            .into_iter()
            .find(|p| p.name().eq_ignore_ascii_case(name))
    }

    /// `(azimuth_deg, elevation_deg)` of this preset.
    #[must_use]
    pub const fn angles_deg(self) -> (f64, f64) {
        match self {
            Self::Front => (-90.0, 0.0),
            Self::Side => (0.0, 0.0),
            Self::Top => (-90.0, 90.0),
            Self::Phi30 => (-30.0, 30.0),
            Self::Phi60 => (-30.0, 60.0),
        }
    }
}

/// The canvas being drawn on, measured in dots, with y pointing up.
///
/// `dot_aspect` is a dot's height divided by its width on screen. It is a property of the font and
/// the canvas marker, so the caller supplies it; [`Viewport::from_cells`] derives it from a cell's
/// shape.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Viewport {
    /// Canvas width in dots; x runs over `0..width_dots`.
    pub width_dots: f64,
    /// Canvas height in dots; y runs over `0..height_dots`, upwards.
    pub height_dots: f64,
    /// A dot's height over its width on screen.
    pub dot_aspect: f64,
}

impl Viewport {
    /// A typical terminal cell's height over its width.
    pub const CELL_ASPECT: f64 = 2.0;

    /// A viewport of `width_dots` × `height_dots` dots of the given shape.
    #[must_use]
    pub const fn new(width_dots: f64, height_dots: f64, dot_aspect: f64) -> Self {
        Self {
            width_dots,
            height_dots,
            dot_aspect,
        }
    }

    /// The viewport of a canvas `cols` × `rows` cells wide whose marker puts `dots_x` × `dots_y`
    /// dots in each cell, for cells [`CELL_ASPECT`](Self::CELL_ASPECT) times taller than wide.
    ///
    /// The dot aspect is then `CELL_ASPECT · dots_x / dots_y`: braille (2 × 4) dots come out
    /// square, half blocks (1 × 2) square, and one dot per cell (1 × 1) twice as tall as wide.
    ///
    /// ```
    /// use workcell::draw::projection::Viewport;
    /// let braille = Viewport::from_cells(160, 50, 2, 4);
    /// assert_eq!((braille.width_dots, braille.height_dots), (320.0, 200.0));
    /// assert_eq!(braille.dot_aspect, 1.0);
    /// assert_eq!(Viewport::from_cells(80, 24, 1, 1).dot_aspect, 2.0);
    /// ```
    #[must_use]
    pub fn from_cells(cols: u16, rows: u16, dots_x: u16, dots_y: u16) -> Self {
        let (dx, dy) = (f64::from(dots_x), f64::from(dots_y));
        Self {
            width_dots: f64::from(cols) * dx,
            height_dots: f64::from(rows) * dy,
            dot_aspect: if dy > 0.0 {
                Self::CELL_ASPECT * dx / dy
            } else {
                0.0
            },
        }
    }

    /// Whether anything can be drawn: finite, positive size and aspect.
    #[must_use]
    pub fn is_drawable(&self) -> bool {
        [self.width_dots, self.height_dots, self.dot_aspect]
            .iter()
            .all(|v| v.is_finite() && *v > 0.0)
    }

    /// The centre of the canvas in dots.
    #[must_use]
    pub fn center(&self) -> Point2<f64> {
        Point2::new(self.width_dots / 2.0, self.height_dots / 2.0)
    }
}

/// A world point on the canvas: position in dots and distance along the view direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProjectedPoint {
    /// Dots from the left edge.
    pub x: f64,
    /// Dots from the bottom edge (y up).
    pub y: f64,
    /// Millimetres along the view direction from the eye plane; larger is farther.
    ///
    /// The target is at `eye_distance_mm` for both kinds, so depths are comparable after a toggle.
    pub depth: f64,
}

/// A turntable camera orbiting a target point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// World point the camera looks at; it lands at the viewport centre plus `pan`.
    pub target: Point3<f64>,
    /// Direction of the eye from the target in the xy plane, degrees from +x towards +y.
    pub azimuth_deg: f64,
    /// Angle of the eye above the xy plane, degrees in −90..=90.
    pub elevation_deg: f64,
    /// Magnification; 1 fits [`Camera::FIT_WIDTH_MM`] across the viewport.
    pub zoom: f64,
    /// Screen offset of the target from the viewport centre, in dots (y up).
    pub pan: Vector2<f64>,
    /// Orthographic or perspective.
    pub kind: ProjectionKind,
    /// Distance from the eye to the target in perspective; also the target's depth in both kinds.
    pub eye_distance_mm: f64,
}

impl Default for Camera {
    /// A 3/4 view of the paper's cell (bases at (0, ±750, 0), reach about 1500 mm, pedestals down
    /// to z ≈ −700), centred on the cell and zoomed out far enough to show all of it.
    fn default() -> Self {
        Self {
            target: Point3::new(250.0, 0.0, 300.0),
            azimuth_deg: -30.0,
            elevation_deg: 25.0,
            zoom: 0.7,
            pan: Vector2::zeros(),
            kind: ProjectionKind::Orthographic,
            eye_distance_mm: 6000.0,
        }
    }
}

impl Camera {
    /// World width in millimetres that spans the viewport at `zoom = 1`.
    pub const FIT_WIDTH_MM: f64 = 4000.0;
    /// Smallest zoom `zoom_by` allows (a 200 m wide view).
    pub const MIN_ZOOM: f64 = 0.02;
    /// Largest zoom `zoom_by` allows (a 40 mm wide view).
    pub const MAX_ZOOM: f64 = 100.0;
    /// Perspective points closer to the eye plane than this are not projected.
    pub const NEAR_MM: f64 = 10.0;

    /// The default camera turned to a preset's angles.
    #[must_use]
    pub fn preset(preset: ViewPreset) -> Self {
        let mut camera = Self::default();
        camera.set_angles(preset);
        camera
    }

    /// Turns this camera to a preset's angles, keeping target, zoom, pan and kind.
    pub fn set_angles(&mut self, preset: ViewPreset) {
        (self.azimuth_deg, self.elevation_deg) = preset.angles_deg();
    }

    /// Orbits around the target; the azimuth wraps to (−180, 180], the elevation is clamped to ±90.
    ///
    /// Non-finite steps are ignored.
    pub fn orbit(&mut self, d_azimuth_deg: f64, d_elevation_deg: f64) {
        if d_azimuth_deg.is_finite() {
            let mut az = (self.azimuth_deg + d_azimuth_deg).rem_euclid(360.0);
            if az > 180.0 {
                az -= 360.0;
            }
            if az.is_finite() {
                self.azimuth_deg = az;
            }
        }
        if d_elevation_deg.is_finite() {
            let el = (self.elevation_deg + d_elevation_deg).clamp(-90.0, 90.0);
            if el.is_finite() {
                self.elevation_deg = el;
            }
        }
    }

    /// Multiplies the zoom, clamped to [`MIN_ZOOM`](Self::MIN_ZOOM)..=[`MAX_ZOOM`](Self::MAX_ZOOM).
    ///
    /// Non-finite or non-positive factors are ignored.
    pub fn zoom_by(&mut self, factor: f64) {
        if !(factor.is_finite() && factor > 0.0) {
            return;
        }
        let base = if self.zoom.is_finite() && self.zoom > 0.0 {
            self.zoom
        } else {
            Self::default().zoom
        };
        self.zoom = (base * factor).clamp(Self::MIN_ZOOM, Self::MAX_ZOOM);
    }

    /// Moves the picture by `(dx, dy)` dots (y up); non-finite steps are ignored.
    pub fn pan_by(&mut self, dx: f64, dy: f64) {
        if dx.is_finite() && dy.is_finite() {
            self.pan += Vector2::new(dx, dy);
        }
    }

    /// Switches between orthographic and perspective.
    pub fn toggle_kind(&mut self) {
        self.kind = self.kind.toggled();
    }

    /// Back to [`Camera::default`], projection kind included.
    pub fn reset(&mut self) {
        *self = Self::default();
    }

    /// Unit vector from the eye towards the target.
    #[must_use]
    pub fn view_direction(&self) -> Vector3<f64> {
        Basis::new(self.azimuth_deg, self.elevation_deg).forward
    }

    /// Unit world vector that points right on screen.
    #[must_use]
    pub fn right(&self) -> Vector3<f64> {
        Basis::new(self.azimuth_deg, self.elevation_deg).right
    }

    /// Unit world vector that points up on screen.
    #[must_use]
    pub fn up(&self) -> Vector3<f64> {
        Basis::new(self.azimuth_deg, self.elevation_deg).up
    }

    /// The perspective eye point, `eye_distance_mm` before the target against the view direction.
    #[must_use]
    pub fn eye(&self) -> Point3<f64> {
        self.target - self.view_direction() * self.eye_distance_mm
    }

    /// Horizontal dots per millimetre at the target's depth, or `None` for a degenerate setup.
    #[must_use]
    pub fn dots_per_mm(&self, vp: &Viewport) -> Option<f64> {
        ViewTransform::new(self, vp).map(|t| t.scale)
    }

    /// Where `p` lands on the canvas, or `None`.
    ///
    /// `None` for a perspective point less than [`NEAR_MM`](Self::NEAR_MM) in front of the eye
    /// (or behind it), and for input that cannot be drawn at all: a non-finite point, an
    /// undrawable viewport ([`Viewport::is_drawable`]), or a non-finite or non-positive zoom or
    /// eye distance. Points outside the viewport are still returned.
    #[must_use]
    pub fn project(&self, p: &Point3<f64>, vp: &Viewport) -> Option<ProjectedPoint> {
        let t = ViewTransform::new(self, vp)?;
        let v = t.view_coords(p);
        let s = t.screen_point(&v)?;
        Some(ProjectedPoint {
            x: s.x,
            y: s.y,
            depth: v.z,
        })
    }
}

/// `(sin, cos)` of an angle in degrees, exact at multiples of 90° so that the axis-aligned
/// presets give exactly axis-aligned screen vectors (edge-on faces then have exactly no area).
fn sin_cos_deg(deg: f64) -> (f64, f64) {
    let r = deg.rem_euclid(360.0);
    if r == 0.0 {
        (0.0, 1.0)
    } else if r == 90.0 {
        (1.0, 0.0)
    } else if r == 180.0 {
        (0.0, -1.0)
    } else if r == 270.0 {
        (-1.0, 0.0)
    } else {
        deg.to_radians().sin_cos()
    }
}

/// The camera's orthonormal frame in world coordinates.
#[derive(Debug, Clone, Copy)]
struct Basis {
    right: Vector3<f64>,
    up: Vector3<f64>,
    forward: Vector3<f64>,
}

impl Basis {
    fn new(azimuth_deg: f64, elevation_deg: f64) -> Self {
        let (sa, ca) = sin_cos_deg(azimuth_deg);
        let (se, ce) = sin_cos_deg(elevation_deg);
        // Written out from the angles rather than from cross products with world z, so the frame
        // stays well defined looking straight down or up.
        Self {
            right: Vector3::new(-sa, ca, 0.0),
            up: Vector3::new(-se * ca, -se * sa, ce),
            forward: Vector3::new(-ce * ca, -ce * sa, -se),
        }
    }
}

/// A camera and viewport resolved once per frame into the numbers the inner loops need.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ViewTransform {
    target: Point3<f64>,
    basis: Basis,
    perspective: bool,
    eye_distance: f64,
    /// Horizontal dots per millimetre at the target's depth.
    scale: f64,
    inv_aspect: f64,
    center: Point2<f64>,
}

impl ViewTransform {
    /// `None` when the camera or viewport cannot produce a finite picture.
    pub(crate) fn new(camera: &Camera, vp: &Viewport) -> Option<Self> {
        if !vp.is_drawable() {
            return None;
        }
        let finite = camera.target.coords.iter().all(|v| v.is_finite())
            && camera.azimuth_deg.is_finite()
            && camera.elevation_deg.is_finite()
            && camera.pan.iter().all(|v| v.is_finite())
            && camera.eye_distance_mm.is_finite()
            && camera.zoom.is_finite();
        if !finite || camera.zoom <= 0.0 {
            return None;
        }
        let perspective = camera.kind == ProjectionKind::Perspective;
        if perspective && camera.eye_distance_mm <= Camera::NEAR_MM {
            return None;
        }
        // Fit to the smaller physical extent so a tall, narrow canvas still shows the whole width.
        let fit_dots = vp.width_dots.min(vp.height_dots * vp.dot_aspect);
        let scale = camera.zoom * fit_dots / Camera::FIT_WIDTH_MM;
        if !(scale.is_finite() && scale > 0.0) {
            return None;
        }
        Some(Self {
            target: camera.target,
            basis: Basis::new(camera.azimuth_deg, camera.elevation_deg),
            perspective,
            eye_distance: camera.eye_distance_mm,
            scale,
            inv_aspect: 1.0 / vp.dot_aspect,
            center: vp.center() + camera.pan,
        })
    }

    /// Camera coordinates in mm: x right, y up, z depth from the eye plane (larger is farther).
    pub(crate) fn view_coords(&self, p: &Point3<f64>) -> Vector3<f64> {
        let d = p - self.target;
        Vector3::new(
            d.dot(&self.basis.right),
            d.dot(&self.basis.up),
            d.dot(&self.basis.forward) + self.eye_distance,
        )
    }

    pub(crate) const fn is_perspective(&self) -> bool {
        self.perspective
    }

    /// Canvas position of a camera-space point; `None` if too close in perspective or not finite.
    pub(crate) fn screen_point(&self, v: &Vector3<f64>) -> Option<Point2<f64>> {
        let k = if self.perspective {
            if v.z.is_nan() || v.z < Camera::NEAR_MM {
                return None;
            }
            self.eye_distance / v.z
        } else {
            1.0
        };
        let s = self.scale * k;
        let p = Point2::new(
            self.center.x + v.x * s,
            self.center.y + v.y * s * self.inv_aspect,
        );
        (p.x.is_finite() && p.y.is_finite()).then_some(p)
    }

    /// A function of depth that is affine across the screen: depth itself for parallel rays,
    /// its reciprocal for central projection (the usual 1/z interpolation).
    pub(crate) fn depth_key(&self, depth: f64) -> f64 {
        if self.perspective { 1.0 / depth } else { depth }
    }

    /// Inverse of [`depth_key`](Self::depth_key).
    pub(crate) fn depth_from_key(&self, key: f64) -> f64 {
        if self.perspective { 1.0 / key } else { key }
    }

    /// The part of a camera-space segment in front of the near plane (all of it for parallel rays).
    pub(crate) fn clip_near(
        &self,
        a: Vector3<f64>,
        b: Vector3<f64>,
    ) -> Option<(Vector3<f64>, Vector3<f64>)> {
        if !self.perspective {
            return Some((a, b));
        }
        let near = Camera::NEAR_MM;
        match (a.z >= near, b.z >= near) {
            (true, true) => Some((a, b)),
            (false, false) => None,
            (true, false) => Some((a, lerp_to_near(a, b))),
            (false, true) => Some((lerp_to_near(b, a), b)),
        }
    }
}

/// The point on segment `inside`–`outside` where it crosses the near plane.
pub(crate) fn lerp_to_near(inside: Vector3<f64>, outside: Vector3<f64>) -> Vector3<f64> {
    let t = (inside.z - Camera::NEAR_MM) / (inside.z - outside.z);
    let mut p = inside + (outside - inside) * t;
    // Rounding may leave the point a hair behind the plane, where it would not project.
    p.z = Camera::NEAR_MM;
    p
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn basis_is_orthonormal_and_right_handed_with_backward_view() {
        for (az, el) in [(-30.0, 25.0), (17.0, -80.0), (123.0, 90.0), (0.0, 0.0)] {
            let b = Basis::new(az, el);
            for v in [b.right, b.up, b.forward] {
                assert!((v.norm() - 1.0).abs() < 1e-12);
            }
            assert!(b.right.dot(&b.up).abs() < 1e-12);
            assert!(b.right.dot(&b.forward).abs() < 1e-12);
            // Screen right × screen up points out of the screen, towards the eye.
            assert!((b.right.cross(&b.up) + b.forward).norm() < 1e-12);
        }
    }

    #[test]
    fn orbit_wraps_azimuth_and_clamps_elevation() {
        let mut c = Camera::preset(ViewPreset::Side);
        c.orbit(190.0, 100.0);
        assert_eq!(c.azimuth_deg, -170.0);
        assert_eq!(c.elevation_deg, 90.0);
        c.orbit(f64::NAN, -300.0);
        assert_eq!(c.azimuth_deg, -170.0);
        assert_eq!(c.elevation_deg, -90.0);
    }

    #[test]
    fn zoom_is_clamped_and_ignores_bad_factors() {
        let mut c = Camera::default();
        c.zoom_by(1e9);
        assert_eq!(c.zoom, Camera::MAX_ZOOM);
        c.zoom_by(0.0);
        c.zoom_by(f64::NAN);
        assert_eq!(c.zoom, Camera::MAX_ZOOM);
        c.zoom_by(1e-12);
        assert_eq!(c.zoom, Camera::MIN_ZOOM);
    }

    #[test]
    fn near_clip_keeps_the_front_part() {
        let c = Camera {
            kind: ProjectionKind::Perspective,
            ..Camera::default()
        };
        let t = ViewTransform::new(&c, &Viewport::new(100.0, 100.0, 1.0)).unwrap();
        let (a, b) = t
            .clip_near(
                Vector3::new(0.0, 0.0, 100.0),
                Vector3::new(0.0, 0.0, -100.0),
            )
            .unwrap();
        assert_eq!(a.z, 100.0);
        assert_eq!(b.z, Camera::NEAR_MM);
        assert!(t.screen_point(&b).is_some());
    }
}
