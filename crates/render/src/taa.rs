//! Temporal antialiasing for a camera move: a jittered projection per frame, motion vectors
//! of the camera from the frame's depth, and the history resolve of [`crate::post`].
//!
//! In: the frames the [`crate::Renderer`] draws with [`crate::RenderSettings::jitter`] set from
//! [`crate::post::taa_jitter`], their depth, and the camera of each frame. Out: one antialiased
//! linear RGBA image per frame.
//!
//! Per frame ([`TemporalAa::accumulate`]):
//! 1. **Jitter**: frame `i` is drawn with the projection translated by Halton (2, 3) point
//!    `i mod period` ([`TemporalAa::next_settings`] sets [`RenderSettings::jitter`]), so over a
//!    cycle each pixel is sampled at `period` well-spread points of its square.
//! 2. **Motion vectors** ([`camera_motion`]): each pixel's surface point, unprojected from the
//!    frame's depth with the matrix it was drawn with, projected by this and the previous camera.
//! 3. **Reprojection** of the history by them ([`crate::post::reproject`], bilinear).
//! 4. **Resolve**: `alpha * current + (1 - alpha) * history`, the history first clamped to the
//!    current 3 x 3 neighbourhood ([`HistoryRule`]; [`crate::post::taa_resolve`]).
//!
//! It also reports where the history is wrong: a pixel is *disoccluded* when its surface point
//! was not what the previous frame showed at the reprojected position (the 3 x 3 previous
//! pixels there are all more than 2 % nearer). That mask is where ghosting
//! lives, and where the example measures it.

use crate::error::RenderError;
use crate::output::Frame;
use crate::post::{reproject, taa_jitter, taa_resolve_weighted};
use crate::scene::Camera;
use crate::settings::RenderSettings;
use nyquist_math::glam::{DMat4, DVec2, DVec3, DVec4, Mat4, Vec4};

/// The clip-space translation that moves the image by `jitter` pixels (x right, y down) on a
/// `width x height` target: `x_clip += 2 jx / W * w`, `y_clip -= 2 jy / H * w`, so that after
/// the divide and the viewport every vertex moves by exactly `jitter` in window space.
/// Multiply it on the left of the projection.
///
/// ```
/// use nyquist_render::glam::{Vec4, Vec4Swizzles};
/// use nyquist_render::taa::jitter_matrix;
/// let m = jitter_matrix([0.25, -0.5], 100, 50);
/// let c = m * Vec4::new(0.0, 0.0, 0.3, 2.0);
/// // NDC x moves by 2 * 0.25 / 100, NDC y by +2 * 0.5 / 50 (window y points down).
/// assert!((c.x / c.w - 0.005).abs() < 1e-7 && (c.y / c.w - 0.02).abs() < 1e-7);
/// assert_eq!(c.zw(), Vec4::new(0.0, 0.0, 0.3, 2.0).zw());
/// ```
pub fn jitter_matrix(jitter: [f32; 2], width: u32, height: u32) -> Mat4 {
    let a = 2.0 * jitter[0] / width.max(1) as f32;
    let b = -2.0 * jitter[1] / height.max(1) as f32;
    Mat4::from_cols(Vec4::X, Vec4::Y, Vec4::Z, Vec4::new(a, b, 0.0, 1.0))
}

/// The clip-from-world matrix of `camera` for a `width x height` image, jittered by `jitter`
/// pixels, as the renderer builds it.
///
/// # Errors
/// [`RenderError::Camera`] when the camera defines no view or projection.
pub fn view_projection(
    camera: &Camera,
    width: u32,
    height: u32,
    reversed: bool,
    jitter: [f32; 2],
) -> Result<DMat4, RenderError> {
    let aspect = width as f32 / height.max(1) as f32;
    let m = jitter_matrix(jitter, width, height)
        * camera.projection(aspect, reversed)?
        * Mat4::from(camera.view()?);
    Ok(m.as_dmat4())
}

/// A `width x height` frame's depth turned back into world points: `depth` is the frame's
/// window depth per pixel centre (NaN where nothing was drawn: the far plane is used there),
/// `clip_from_world` the jittered matrix it was rendered with.
fn world_points(depth: &[f32], width: u32, height: u32, clip_from_world: DMat4) -> Vec<DVec3> {
    let inv = clip_from_world.inverse();
    let (w, h) = (f64::from(width), f64::from(height));
    let mut out = Vec::with_capacity(depth.len());
    for (i, &z) in depth.iter().enumerate() {
        let (x, y) = (
            (i % width as usize) as f64 + 0.5,
            (i / width as usize) as f64 + 0.5,
        );
        let z = if z.is_finite() { f64::from(z) } else { 1.0 };
        let p = inv * DVec4::new(2.0 * x / w - 1.0, 1.0 - 2.0 * y / h, z, 1.0);
        out.push(p.truncate() / p.w);
    }
    out
}

/// Window position (pixels) and depth of world point `p` under `clip_from_world`.
fn project(clip_from_world: DMat4, p: DVec3, width: u32, height: u32) -> DVec3 {
    let c = clip_from_world * p.extend(1.0);
    let inv_w = 1.0 / c.w;
    DVec3::new(
        (c.x * inv_w + 1.0) * f64::from(width) * 0.5,
        (1.0 - c.y * inv_w) * f64::from(height) * 0.5,
        c.z * inv_w,
    )
}

/// Motion vectors of a static scene seen by a moving camera, from the frame's depth: for each
/// pixel, its surface point `X` (unprojected with the jittered matrix the frame was drawn with),
/// and `motion = p_now(X) - p_before(X)`, both positions in *unjittered* window pixels. So
/// [`crate::post::reproject`], which reads the history at `centre - motion`, reads it where the
/// pixel's surface was in the previous (accumulated, unjittered) image, plus this frame's
/// jitter. Objects that move on their own are not covered (the renderer has no per-object
/// previous transforms). The frame's depth is its sample 0's: render TAA frames with one sample
/// per pixel, where sample 0 is the pixel centre.
///
/// # Errors
/// [`RenderError::Camera`] for a camera without a view, [`RenderError::Size`] when `depth` is
/// not `width * height`.
pub fn camera_motion(
    depth: &[f32],
    settings: &RenderSettings,
    current: &Camera,
    previous: &Camera,
) -> Result<Vec<[f32; 2]>, RenderError> {
    let (w, h) = (settings.width, settings.height);
    check_len(depth.len(), w, h)?;
    let rev = settings.reversed_depth;
    let drawn = view_projection(current, w, h, rev, settings.jitter)?;
    let now = view_projection(current, w, h, rev, [0.0, 0.0])?;
    let before = view_projection(previous, w, h, rev, [0.0, 0.0])?;
    Ok(motion_of(
        &world_points(depth, w, h, drawn),
        now,
        before,
        w,
        h,
    ))
}

/// `p_now(x) - p_before(x)` in window pixels for each point.
fn motion_of(
    points: &[DVec3],
    now: DMat4,
    before: DMat4,
    width: u32,
    height: u32,
) -> Vec<[f32; 2]> {
    points
        .iter()
        .map(|&x| {
            let d = project(now, x, width, height) - project(before, x, width, height);
            [d.x as f32, d.y as f32]
        })
        .collect()
}

fn check_len(len: usize, width: u32, height: u32) -> Result<(), RenderError> {
    if width == 0 || height == 0 || len != width as usize * height as usize {
        return Err(RenderError::Size { width, height });
    }
    Ok(())
}

/// What the resolve does with a history colour.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum HistoryRule {
    /// Blend the reprojected history as it is (the ghosting baseline).
    Blend,
    /// Clamp it to the current frame's 3 x 3 neighbourhood box first
    /// ([`crate::post::taa_resolve`]).
    #[default]
    Clamp,
    /// Clamp, and also drop the history where the depth test below says the pixel was just
    /// disoccluded (the current colour is taken there).
    ClampAndReject,
}

/// How the history is read at the reprojected (fractional) position.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum HistorySampling {
    /// Bilinear ([`crate::post::reproject`]): cheap, but each frame's fractional offset is a
    /// small blur, and the blurs accumulate in the history while the camera moves.
    Bilinear,
    /// Catmull-Rom bicubic over 4 x 4 pixels (as most TAA implementations do since
    /// Jimenez 2016, "Filmic SMAA"): keeps the history sharp; its overshoot is removed by the
    /// neighbourhood clamp (and by a clamp at 0 without it).
    #[default]
    CatmullRom,
}

/// The temporal accumulator: call [`TemporalAa::next_settings`] for each frame's settings,
/// render, then [`TemporalAa::accumulate`] with the frame and the camera it was drawn with.
///
/// ```
/// use nyquist_raster::reference::FlatScene;
/// use nyquist_render::flat::{flat_camera, scene_from_flat};
/// use nyquist_render::taa::{HistoryRule, TemporalAa};
/// use nyquist_render::{RenderSettings, Renderer, Shader};
/// let flat = FlatScene::fan(24, 16, 12);
/// let scene = scene_from_flat(&flat).unwrap();
/// let base = RenderSettings { shader: Shader::Unlit, ..RenderSettings::new(24, 16) };
/// let (mut renderer, mut taa) = (Renderer::new(1).unwrap(), TemporalAa::new(0.1, 8, HistoryRule::Clamp));
/// for _ in 0..4 {
///     let s = taa.next_settings(&base);
///     let frame = renderer.render(&scene, &s).unwrap();
///     let out = taa.accumulate(&frame, &flat_camera(), &s).unwrap();
///     assert_eq!(out.image.len(), 24 * 16);
/// }
/// assert_eq!(taa.frames(), 4);
/// ```
#[derive(Clone, Debug)]
pub struct TemporalAa {
    alpha: f32,
    /// The weight of the new frame at `speed_for_max` pixels per frame and faster (equal to
    /// `alpha`: no speed weighting).
    alpha_fast: f32,
    speed_for_max: f32,
    period: u32,
    rule: HistoryRule,
    sampling: HistorySampling,
    frame: u32,
    history: Option<History>,
}

#[derive(Clone, Debug)]
struct History {
    image: Vec<[f32; 4]>,
    since_disocclusion: Vec<u16>,
    /// The view depth (distance along the camera's axis) of each pixel's surface in the last
    /// frame; the far plane where nothing was drawn.
    view_depth: Vec<f64>,
    camera: Camera,
    width: u32,
    height: u32,
}

/// One resolved frame of [`TemporalAa`].
#[derive(Clone, Debug, PartialEq)]
pub struct TaaOutput {
    /// The antialiased linear RGBA image (also the next frame's history).
    pub image: Vec<[f32; 4]>,
    /// Per pixel: whether the surface it shows was not visible at its reprojected position in
    /// the previous frame (or that position is outside the image): where history would ghost.
    pub disoccluded: Vec<bool>,
    /// Per pixel: frames since its surface was last disoccluded (0: this frame), carried along
    /// the motion vectors; `u16::MAX` where it never was since the first frame. The history of
    /// a pixel with a small count still holds some of the occluder's colour: the ghost's trail.
    pub since_disocclusion: Vec<u16>,
}

impl TemporalAa {
    /// An accumulator with blend weight `alpha` for the new frame (0.1 is usual; clamped to
    /// `[0, 1]`), a Halton jitter cycle of `period` frames, and the history `rule`.
    pub fn new(alpha: f32, period: u32, rule: HistoryRule) -> Self {
        let alpha = if alpha.is_nan() {
            1.0
        } else {
            alpha.clamp(0.0, 1.0)
        };
        Self {
            alpha,
            alpha_fast: alpha,
            speed_for_max: 1.0,
            period: period.max(1),
            rule,
            sampling: HistorySampling::CatmullRom,
            frame: 0,
            history: None,
        }
    }

    /// The same accumulator reading its history with `sampling` (Catmull-Rom by default).
    #[must_use]
    pub fn with_sampling(self, sampling: HistorySampling) -> Self {
        Self { sampling, ..self }
    }

    /// The same accumulator with a new-frame weight that grows with the pixel's motion, from
    /// `alpha` at rest linearly to `alpha_fast` at `speed` pixels per frame and beyond: each
    /// frame's resampling blurs the history (see the README), so a moving pixel keeps less of it.
    #[must_use]
    pub fn with_speed_weight(self, alpha_fast: f32, speed: f32) -> Self {
        Self {
            alpha_fast: if alpha_fast.is_nan() {
                self.alpha
            } else {
                alpha_fast.clamp(0.0, 1.0)
            },
            speed_for_max: if speed.is_finite() && speed > 0.0 {
                speed
            } else {
                1.0
            },
            ..self
        }
    }

    /// The new frame's weight for a pixel moving by `motion` pixels.
    fn alpha_for(&self, motion: [f32; 2]) -> f32 {
        let speed = (motion[0] * motion[0] + motion[1] * motion[1]).sqrt();
        let t = (speed / self.speed_for_max).min(1.0);
        self.alpha + (self.alpha_fast - self.alpha) * t
    }

    /// Frames accumulated so far.
    pub fn frames(&self) -> u32 {
        self.frame
    }

    /// `base` with the jitter of the next frame ([`crate::post::taa_jitter`]), the depth
    /// image that the motion vectors read, and the linear image that the history blends.
    pub fn next_settings(&self, base: &RenderSettings) -> RenderSettings {
        RenderSettings {
            jitter: taa_jitter(self.frame, self.period),
            depth_image: true,
            output: crate::settings::OutputFormat::Linear,
            ..*base
        }
    }

    /// Fold `frame` (rendered with `settings` from [`TemporalAa::next_settings`] and seen by
    /// `camera`) into the history. The first frame, and any frame whose size differs from the
    /// history's, starts over from the frame itself.
    ///
    /// # Errors
    /// [`RenderError::Camera`] for a camera without a view; [`RenderError::Post`] or
    /// [`RenderError::Size`] when the frame's buffers do not match `settings`.
    pub fn accumulate(
        &mut self,
        frame: &Frame,
        camera: &Camera,
        settings: &RenderSettings,
    ) -> Result<TaaOutput, RenderError> {
        let (w, h) = (settings.width, settings.height);
        check_len(frame.pixels.len(), w, h)?;
        check_len(frame.depth.len(), w, h)?;
        let rev = settings.reversed_depth;
        let drawn = view_projection(camera, w, h, rev, settings.jitter)?;
        let points = world_points(&frame.depth, w, h, drawn);
        let out = match self.history.take() {
            Some(hist) if hist.width == w && hist.height == h => {
                self.resolve(frame, camera, settings, &hist, &points)?
            }
            _ => TaaOutput {
                image: frame.pixels.clone(),
                disoccluded: vec![true; frame.pixels.len()],
                since_disocclusion: vec![u16::MAX; frame.pixels.len()],
            },
        };
        let axis = view_axis(camera);
        self.history = Some(History {
            image: out.image.clone(),
            since_disocclusion: out.since_disocclusion.clone(),
            view_depth: points.iter().map(|&x| axis.depth(x)).collect(),
            camera: *camera,
            width: w,
            height: h,
        });
        self.frame += 1;
        Ok(out)
    }

    fn resolve(
        &self,
        frame: &Frame,
        camera: &Camera,
        settings: &RenderSettings,
        hist: &History,
        points: &[DVec3],
    ) -> Result<TaaOutput, RenderError> {
        let (w, h) = (settings.width, settings.height);
        let (wu, hu) = (w as usize, h as usize);
        let rev = settings.reversed_depth;
        let now = view_projection(camera, w, h, rev, [0.0, 0.0])?;
        let before = view_projection(&hist.camera, w, h, rev, [0.0, 0.0])?;
        let motion = motion_of(points, now, before, w, h);
        let mut disoccluded = Vec::with_capacity(points.len());
        let mut since_disocclusion = Vec::with_capacity(points.len());
        for (i, (&x, m)) in points.iter().zip(&motion).enumerate() {
            // Where the history is read: centre - motion.
            let at = DVec2::new(
                (i % wu) as f64 + 0.5 - f64::from(m[0]),
                (i / wu) as f64 + 0.5 - f64::from(m[1]),
            );
            let uncovered = !seen_before(hist, x, at);
            disoccluded.push(uncovered);
            since_disocclusion.push(if uncovered {
                0
            } else {
                // The age carried by the history pixel nearest to where it was read.
                let (px, py) = (at.x.floor() as usize, at.y.floor() as usize);
                hist.since_disocclusion[py.min(hu - 1) * wu + px.min(wu - 1)].saturating_add(1)
            });
        }
        let reprojected = match self.sampling {
            HistorySampling::Bilinear => reproject(&hist.image, &motion, wu, hu)?,
            HistorySampling::CatmullRom => reproject_catmull_rom(&hist.image, &motion, wu, hu),
        };
        let image = match self.rule {
            HistoryRule::Blend => frame
                .pixels
                .iter()
                .zip(&reprojected)
                .enumerate()
                .map(|(i, (&c, r))| match r {
                    Some(r) => {
                        let a = self.alpha_for(motion[i]);
                        std::array::from_fn(|k| a * c[k] + (1.0 - a) * r[k].max(0.0))
                    }
                    None => c,
                })
                .collect(),
            HistoryRule::Clamp => taa_resolve_weighted(&frame.pixels, &reprojected, wu, hu, |i| {
                self.alpha_for(motion[i])
            })?,
            HistoryRule::ClampAndReject => {
                let kept: Vec<Option<[f32; 4]>> = reprojected
                    .iter()
                    .zip(&disoccluded)
                    .map(|(r, &d)| if d { None } else { *r })
                    .collect();
                taa_resolve_weighted(&frame.pixels, &kept, wu, hu, |i| self.alpha_for(motion[i]))?
            }
        };
        Ok(TaaOutput {
            image,
            disoccluded,
            since_disocclusion,
        })
    }
}

/// A camera's eye and unit viewing direction, for view depths.
#[derive(Clone, Copy, Debug)]
struct ViewAxis {
    eye: DVec3,
    forward: DVec3,
}

impl ViewAxis {
    fn depth(self, p: DVec3) -> f64 {
        (p - self.eye).dot(self.forward)
    }
}

fn view_axis(camera: &Camera) -> ViewAxis {
    let eye = camera.eye.as_dvec3();
    ViewAxis {
        eye,
        forward: (camera.target.as_dvec3() - eye).normalize_or_zero(),
    }
}

/// Whether surface point `x`, read back at window position `at` of the previous frame, was
/// visible there. It was hidden when all nine previous pixels of the 3 x 3 neighbourhood of
/// the pixel under `at` show a surface nearer (in the previous camera's view depth) than `x`
/// by more than 2 % (and a hundredth of a world unit): something stood in front of it. Outside
/// the image: not seen.
///
/// Requiring the whole neighbourhood keeps two kinds of pixels from being taken for
/// disocclusions: those on surfaces at grazing angles (near the horizon one pixel row spans
/// tens of world units, so a jitter of a third of a pixel changes the depth by far more than
/// 2 %, but the row above is farther) and silhouette pixels whose jittered sample falls on the
/// far surface in one frame and on the near one in the next (the history there is a legitimate
/// blend of both). The price: a disocclusion is seen only where the uncovered band is wider
/// than about 1.5 pixels, so surfaces uncovered more slowly than that per frame are left to the
/// neighbourhood clamp.
fn seen_before(hist: &History, x: DVec3, at: DVec2) -> bool {
    let (w, h) = (i64::from(hist.width), i64::from(hist.height));
    if !(0.0..w as f64).contains(&at.x) || !(0.0..h as f64).contains(&at.y) {
        return false;
    }
    let nearest_allowed = view_axis(&hist.camera).depth(x) * 0.98 - 0.01;
    let (px, py) = (at.x.floor() as i64, at.y.floor() as i64);
    (-1..=1).any(|dy| {
        (-1..=1).any(|dx| {
            let (qx, qy) = ((px + dx).clamp(0, w - 1), (py + dy).clamp(0, h - 1));
            hist.view_depth[(qy * w + qx) as usize] >= nearest_allowed
        })
    })
}

/// The Catmull-Rom weights of the four samples around fractional offset `t` in `[0, 1)` (from
/// sample 1 of 0..4).
fn catmull_rom_weights(t: f32) -> [f32; 4] {
    let (t2, t3) = (t * t, t * t * t);
    [
        -0.5 * t3 + t2 - 0.5 * t,
        1.5 * t3 - 2.5 * t2 + 1.0,
        -1.5 * t3 + 2.0 * t2 + 0.5 * t,
        0.5 * t3 - 0.5 * t2,
    ]
}

/// [`crate::post::reproject`] with a Catmull-Rom bicubic fetch (4 x 4 pixels, clamp-to-edge
/// addressing, so nothing outside the image is read). The buffers are `width * height` (the
/// caller checked).
fn reproject_catmull_rom(
    history: &[[f32; 4]],
    motion: &[[f32; 2]],
    width: usize,
    height: usize,
) -> Vec<Option<[f32; 4]>> {
    let at = |x: i64, y: i64| {
        let x = x.clamp(0, width as i64 - 1) as usize;
        let y = y.clamp(0, height as i64 - 1) as usize;
        history[y * width + x]
    };
    let mut out = Vec::with_capacity(history.len());
    for y in 0..height {
        for x in 0..width {
            let [mx, my] = motion[y * width + x];
            let (hx, hy) = (x as f32 + 0.5 - mx, y as f32 + 0.5 - my);
            if !((0.0..width as f32).contains(&hx) && (0.0..height as f32).contains(&hy)) {
                out.push(None);
                continue;
            }
            let (fx, fy) = (hx - 0.5, hy - 0.5);
            let (x0, y0) = (fx.floor(), fy.floor());
            let (wx, wy) = (catmull_rom_weights(fx - x0), catmull_rom_weights(fy - y0));
            let (x0, y0) = (x0 as i64 - 1, y0 as i64 - 1);
            let mut sum = [0.0f32; 4];
            for (j, &wyj) in wy.iter().enumerate() {
                for (i, &wxi) in wx.iter().enumerate() {
                    let p = at(x0 + i as i64, y0 + j as i64);
                    let k = wxi * wyj;
                    for c in 0..4 {
                        sum[c] += k * p[c];
                    }
                }
            }
            out.push(Some(sum));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn speed_weight_grows_with_motion_up_to_its_maximum() {
        let taa = TemporalAa::new(0.1, 8, HistoryRule::Clamp).with_speed_weight(0.5, 2.0);
        assert!((taa.alpha_for([0.0, 0.0]) - 0.1).abs() < 1e-6);
        assert!((taa.alpha_for([1.0, 0.0]) - 0.3).abs() < 1e-6);
        assert!((taa.alpha_for([3.0, -4.0]) - 0.5).abs() < 1e-6);
        // Without it, every pixel weighs alpha; bad parameters fall back to that.
        let plain = TemporalAa::new(0.1, 8, HistoryRule::Clamp);
        assert_eq!(plain.alpha_for([9.0, 9.0]), 0.1);
        let odd = plain.clone().with_speed_weight(f32::NAN, -1.0);
        assert_eq!(odd.alpha_for([9.0, 9.0]), 0.1);
        // The weighted resolve uses each pixel's weight.
        let current = vec![[1.0f32; 4]; 2];
        let history = vec![Some([1.0f32; 4]), Some([1.0f32; 4])];
        let out = taa_resolve_weighted(&current, &history, 2, 1, |i| [0.25, 0.75][i]).unwrap();
        assert_eq!(out, current);
        let bright = vec![[0.0f32; 4], [1.0; 4]];
        let out =
            taa_resolve_weighted(&bright, &[Some([1.0; 4]); 2], 2, 1, |i| [0.25, f32::NAN][i])
                .unwrap();
        // Pixel 0: history 1 within its neighbourhood box [0, 1]: 0.25 * 0 + 0.75 * 1.
        assert!((out[0][0] - 0.75).abs() < 1e-6 && out[1] == [1.0; 4]);
    }

    #[test]
    fn catmull_rom_interpolates_and_keeps_linear_ramps() {
        for t in [0.0f32, 0.25, 0.5, 0.9] {
            let w = catmull_rom_weights(t);
            assert!((w.iter().sum::<f32>() - 1.0).abs() < 1e-6);
            // Reproduces a linear ramp f(i) = i at 1 + t.
            let ramp: f32 = w.iter().enumerate().map(|(i, k)| i as f32 * k).sum();
            assert!((ramp - (1.0 + t)).abs() < 1e-6, "{t}: {ramp}");
        }
        assert_eq!(catmull_rom_weights(0.0), [0.0, 1.0, 0.0, 0.0]);
        // Integer motion reads the history exactly; outside the image there is none.
        let img: Vec<[f32; 4]> = (0..12).map(|i| [i as f32; 4]).collect();
        let r = reproject_catmull_rom(&img, &[[1.0, 0.0]; 12], 4, 3);
        assert_eq!(r[0], None);
        assert_eq!(r[1], Some([0.0; 4]));
        assert_eq!(r[7], Some([6.0; 4]));
    }
}
