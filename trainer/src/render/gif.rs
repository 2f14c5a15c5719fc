//! Animated GIF replays of rollouts, drawn with `plotters` (bitmap backend, encoded with the `gif` crate): per clip a panel with the robot
//! (the URDF's collision shapes, [`super::scene`]) in a fixed 3D view that follows the base, the command, the time
//! and the number of falls, and under it a strip of the world-z CAM of base / legs / arms over the whole rollout with
//! a cursor at the current time. Falls (terminations: the robot is reset) are red lines in the strip and a banner in
//! the view. Several clips (checkpoints) are drawn side by side, frame for frame.
//!
//! Text uses an embedded subset of DejaVu Sans (`font/`, its licence beside it), so no system font is needed.

use super::scene::{outline_points, placed_shapes, rim_points, Limb, PlacedShape};
use crate::evaluate::StepRecord;
use humanoid_dynamics::CollisionGeometry;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// The embedded font (printable ASCII and `± ² · × ω → −` of DejaVu Sans; see `font/README.md`).
static FONT: &[u8] = include_bytes!("font/DejaVuSans-subset.ttf");
pub(crate) const FONT_NAME: &str = "sans-serif";

/// Colours of base, legs and arms: the bodies and their CAM series.
const LIMB_COLOURS: [RGBColor; 3] = [RGBColor(70, 100, 160), RGBColor(225, 115, 25), RGBColor(40, 150, 60)];
const FALL_COLOUR: RGBColor = RGBColor(210, 30, 30);
const GROUND: RGBColor = RGBColor(226, 229, 220);
const GRID: RGBColor = RGBColor(150, 156, 142);
const SHADOW: RGBColor = RGBColor(198, 201, 193);

/// One rollout to draw: a label and environment 0's trace ([`crate::evaluate::rollout`]).
#[derive(Clone, Debug)]
pub struct Clip {
    /// Shown at the top of its panel.
    pub label: String,
    /// One record per policy step.
    pub trace: Vec<StepRecord>,
}

/// How the GIF is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GifOptions {
    /// Frames per second: must divide the policy rate and 100 (GIF delays are hundredths of a second).
    pub fps: u32,
    /// Width of one panel [px]; the height follows (≈ 1.08 × width).
    pub panel_width: u32,
    /// Policy step [s] of the traces.
    pub policy_dt: f64,
}

/// What was written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GifInfo {
    /// Frames in the file.
    pub frames: usize,
    /// Image width [px] (all panels).
    pub width: u32,
    /// Image height [px].
    pub height: u32,
    /// Policy steps per frame.
    pub stride: usize,
}

/// Policy steps per frame for `fps`, or why `fps` cannot be drawn: it must be > 0, divide the policy rate
/// (`1 / policy_dt`, 50 Hz) so that every frame is a simulated step, and divide 100 (a GIF frame lasts a whole
/// number of hundredths of a second).
pub fn frame_stride(fps: u32, policy_dt: f64) -> Result<usize, String> {
    let rate = 1.0 / policy_dt;
    let rate_hz = rate.round() as u32;
    let allowed: Vec<String> =
        (1..=rate_hz.min(100)).filter(|f| rate_hz.is_multiple_of(*f) && 100 % f == 0).map(|f| f.to_string()).collect();
    let why = format!(
        "--fps {fps}: must divide the policy rate {rate_hz} Hz and 100 (GIF frame times are hundredths of a second): {}",
        allowed.join(", ")
    );
    if fps == 0 || (rate - rate_hz as f64).abs() > 1e-9 || !rate_hz.is_multiple_of(fps) || 100 % fps != 0 {
        return Err(why);
    }
    Ok((rate_hz / fps) as usize)
}

/// Panel height for a panel width.
pub fn panel_height(panel_width: u32) -> u32 {
    view_height(panel_width) + strip_height(panel_width)
}

fn view_height(w: u32) -> u32 {
    (w as f64 * 0.75).round() as u32
}

fn strip_height(w: u32) -> u32 {
    (w as f64 * 0.33).round() as u32
}

/// Registers the embedded font with plotters (once).
pub(crate) fn register_font() -> Result<(), String> {
    static DONE: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    let ok = *DONE.get_or_init(|| plotters::style::register_font(FONT_NAME, FontStyle::Normal, FONT).is_ok());
    if ok {
        Ok(())
    } else {
        Err("the embedded font could not be read".into())
    }
}

/// Writes the clips side by side as an animated GIF at `path` (looping). Every clip must have the same number of
/// steps; frame `k` shows step `(k + 1)·stride − 1` of each.
///
/// Each frame is drawn by plotters into an RGB buffer; the file has one global palette (63 colours, NeuQuant
/// trained on the first, middle and last frames) and every frame after the first stores only the rectangle that
/// changed, unchanged pixels in it transparent. That keeps a README-sized replay to a few hundred kB where
/// plotters' own GIF backend (a full frame and palette each) writes ten times more.
pub fn write_gif(path: &Path, clips: &[Clip], options: &GifOptions) -> Result<GifInfo, String> {
    let stride = frame_stride(options.fps, options.policy_dt)?;
    let steps = clips.first().map(|c| c.trace.len()).ok_or("no clip to draw")?;
    if clips.iter().any(|c| c.trace.len() != steps) {
        return Err("the clips have different lengths".into());
    }
    if !(64..=4096).contains(&options.panel_width) {
        return Err(format!("--width {}: expected 64 to 4096 pixels per panel", options.panel_width));
    }
    let frames = steps / stride;
    if frames == 0 {
        return Err(format!("{steps} steps make no frame at {} frames/s: roll out longer", options.fps));
    }
    let width = options.panel_width * clips.len() as u32;
    let height = panel_height(options.panel_width);
    if width > u16::MAX as u32 {
        return Err(format!("{width} px is wider than a GIF can be"));
    }
    register_font()?;
    let seconds = steps as f64 * options.policy_dt;
    let cam_range = cam_range(clips);
    let draw = |k: usize| -> Result<Vec<u8>, String> {
        let mut rgb = vec![255u8; 3 * (width * height) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut rgb, (width, height)).into_drawing_area();
            let step = (k + 1) * stride - 1;
            for (i, clip) in clips.iter().enumerate() {
                let panel =
                    root.clone().shrink(((i as u32 * options.panel_width) as i32, 0), (options.panel_width, height));
                draw_panel(&panel, clip, step, options.policy_dt, seconds, cam_range)?;
            }
            root.present().map_err(draw_error)?;
        }
        Ok(rgb)
    };
    // The palette, from three frames.
    let mut sample = Vec::new();
    for k in [0, frames / 2, frames - 1] {
        for px in draw(k)?.chunks_exact(3) {
            sample.extend_from_slice(&[px[0], px[1], px[2], 255]);
        }
    }
    let quant = color_quant::NeuQuant::new(10, TRANSPARENT as usize, &sample);
    let mut palette = quant.color_map_rgb();
    palette.extend_from_slice(&[255, 255, 255]); // the transparent entry
    let file = std::fs::File::create(path).map_err(|e| format!("writing {}: {e}", path.display()))?;
    let write_error = |e: gif::EncodingError| format!("writing {}: {e}", path.display());
    let mut encoder =
        gif::Encoder::new(std::io::BufWriter::new(file), width as u16, height as u16, &palette).map_err(write_error)?;
    encoder.set_repeat(gif::Repeat::Infinite).map_err(write_error)?;
    let delay = (100 / options.fps) as u16;
    let mut cache = std::collections::HashMap::new();
    let mut previous: Option<Vec<u8>> = None;
    for k in 0..frames {
        let rgb = draw(k)?;
        let indices: Vec<u8> = rgb
            .chunks_exact(3)
            .map(|px| {
                *cache.entry([px[0], px[1], px[2]]).or_insert_with(|| quant.index_of(&[px[0], px[1], px[2], 255]) as u8)
            })
            .collect();
        let frame = match &previous {
            None => gif::Frame {
                width: width as u16,
                height: height as u16,
                buffer: indices.clone().into(),
                ..Default::default()
            },
            Some(prev) => changed_rectangle(prev, &indices, width as usize, height as usize),
        };
        let frame = gif::Frame { delay, dispose: gif::DisposalMethod::Keep, ..frame };
        encoder.write_frame(&frame).map_err(write_error)?;
        previous = Some(indices);
    }
    drop(encoder);
    Ok(GifInfo { frames, width, height, stride })
}

/// The palette index that stands for "as in the previous frame".
const TRANSPARENT: u8 = 63;

/// The smallest rectangle holding every pixel where `next` differs from `prev` (whole images of `width × height`
/// palette indices), as a frame whose unchanged pixels are transparent; a 1 × 1 transparent frame when nothing
/// changed.
fn changed_rectangle(prev: &[u8], next: &[u8], width: usize, height: usize) -> gif::Frame<'static> {
    let (mut x0, mut y0, mut x1, mut y1) = (width, height, 0, 0);
    for y in 0..height {
        for x in 0..width {
            if prev[y * width + x] != next[y * width + x] {
                (x0, y0, x1, y1) = (x0.min(x), y0.min(y), x1.max(x), y1.max(y));
            }
        }
    }
    if x0 > x1 {
        return gif::Frame {
            width: 1,
            height: 1,
            buffer: vec![TRANSPARENT].into(),
            transparent: Some(TRANSPARENT),
            ..Default::default()
        };
    }
    let mut buffer = Vec::with_capacity((x1 - x0 + 1) * (y1 - y0 + 1));
    for y in y0..=y1 {
        for x in x0..=x1 {
            let i = y * width + x;
            buffer.push(if prev[i] == next[i] { TRANSPARENT } else { next[i] });
        }
    }
    gif::Frame {
        left: x0 as u16,
        top: y0 as u16,
        width: (x1 - x0 + 1) as u16,
        height: (y1 - y0 + 1) as u16,
        buffer: buffer.into(),
        transparent: Some(TRANSPARENT),
        ..Default::default()
    }
}

fn draw_error<E: std::fmt::Debug>(e: E) -> String {
    format!("drawing the GIF: {e:?}")
}

/// The symmetric y range of the CAM strips: the largest |CAM z| of any limb in any clip.
fn cam_range(clips: &[Clip]) -> f64 {
    let m = clips
        .iter()
        .flat_map(|c| c.trace.iter().flat_map(|r| r.cam_z))
        .filter(|x| x.is_finite())
        .fold(0.0, |m: f64, x| m.max(x.abs()));
    if m > 0.0 {
        1.1 * m
    } else {
        1.0
    }
}

/// Orthographic camera at a fixed direction, its target following the base in x and y.
struct Camera {
    target: [f64; 3],
    right: [f64; 3],
    up: [f64; 3],
    /// Unit vector from the target towards the camera: larger `p·eye` is nearer.
    eye: [f64; 3],
    scale: f64,
    center: (f64, f64),
}

fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

impl Camera {
    /// Looking from the robot's front right (azimuth −70° from +x), 12° above the horizon, at the point 0.45 m above
    /// the ground under the base.
    fn following(base: [f64; 3], width: f64, height: f64) -> Camera {
        let (az, el) = ((-70.0f64).to_radians(), 12.0f64.to_radians());
        let eye = [el.cos() * az.cos(), el.cos() * az.sin(), el.sin()];
        let right = {
            let r = [-eye[1], eye[0], 0.0];
            let n = (r[0] * r[0] + r[1] * r[1]).sqrt();
            [r[0] / n, r[1] / n, 0.0]
        };
        let up = [
            eye[1] * right[2] - eye[2] * right[1],
            eye[2] * right[0] - eye[0] * right[2],
            eye[0] * right[1] - eye[1] * right[0],
        ];
        // 1.3 m of height in the view, the target a little below the middle (room for the text above).
        Camera {
            target: [base[0], base[1], 0.45],
            right,
            up,
            eye,
            scale: height / 1.3,
            center: (width / 2.0, height * 0.56),
        }
    }

    fn project(&self, p: &[f64; 3]) -> (f64, f64) {
        let d = [p[0] - self.target[0], p[1] - self.target[1], p[2] - self.target[2]];
        (self.center.0 + self.scale * dot(&d, &self.right), self.center.1 - self.scale * dot(&d, &self.up))
    }

    fn depth(&self, p: &[f64; 3]) -> f64 {
        dot(&[p[0] - self.target[0], p[1] - self.target[1], p[2] - self.target[2]], &self.eye)
    }
}

/// Convex hull (Andrew's monotone chain), counter-clockwise.
fn convex_hull(mut points: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    points.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
    points.dedup();
    if points.len() < 3 {
        return points;
    }
    let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0);
    let mut hull: Vec<(f64, f64)> = Vec::with_capacity(2 * points.len());
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &(f64, f64)>> =
            if pass == 0 { Box::new(points.iter()) } else { Box::new(points.iter().rev()) };
        for &p in iter {
            while hull.len() >= start + 2 && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0 {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    hull
}

/// Sutherland–Hodgman: the part of polygon `poly` inside the rectangle `[0, w] × [0, h]`.
fn clip_polygon(poly: &[(f64, f64)], w: f64, h: f64) -> Vec<(f64, f64)> {
    let mut out = poly.to_vec();
    let edges: [(usize, f64, bool); 4] = [(0, 0.0, true), (0, w, false), (1, 0.0, true), (1, h, false)];
    for (axis, bound, keep_above) in edges {
        let get = |p: &(f64, f64)| if axis == 0 { p.0 } else { p.1 };
        let inside = |p: &(f64, f64)| if keep_above { get(p) >= bound } else { get(p) <= bound };
        let input = std::mem::take(&mut out);
        for (i, cur) in input.iter().enumerate() {
            let prev = &input[(i + input.len() - 1) % input.len()];
            let cross_at = || {
                let t = (bound - get(prev)) / (get(cur) - get(prev));
                (prev.0 + t * (cur.0 - prev.0), prev.1 + t * (cur.1 - prev.1))
            };
            match (inside(prev), inside(cur)) {
                (true, true) => out.push(*cur),
                (true, false) => out.push(cross_at()),
                (false, true) => {
                    out.push(cross_at());
                    out.push(*cur);
                }
                (false, false) => {}
            }
        }
        if out.is_empty() {
            break;
        }
    }
    out
}

fn pixels(poly: &[(f64, f64)]) -> Vec<(i32, i32)> {
    poly.iter().map(|&(x, y)| (x.round() as i32, y.round() as i32)).collect()
}

fn shade(c: RGBColor, f: f64) -> RGBColor {
    let s = |v: u8| (v as f64 * f).clamp(0.0, 255.0) as u8;
    RGBColor(s(c.0), s(c.1), s(c.2))
}

fn lighten(c: RGBColor, f: f64) -> RGBColor {
    let s = |v: u8| (v as f64 + (255.0 - v as f64) * f).clamp(0.0, 255.0) as u8;
    RGBColor(s(c.0), s(c.1), s(c.2))
}

type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;

fn fill_polygon(area: &Area, poly: &[(f64, f64)], colour: RGBColor) -> Result<(), String> {
    let (w, h) = area.dim_in_pixel();
    let clipped = clip_polygon(poly, w as f64 - 1.0, h as f64 - 1.0);
    if clipped.len() >= 3 {
        area.draw(&Polygon::new(pixels(&clipped), colour.filled())).map_err(draw_error)?;
    }
    Ok(())
}

fn outline_polygon(area: &Area, poly: &[(f64, f64)], colour: RGBColor) -> Result<(), String> {
    let (w, h) = area.dim_in_pixel();
    let mut clipped = clip_polygon(poly, w as f64 - 1.0, h as f64 - 1.0);
    if clipped.len() >= 2 {
        clipped.push(clipped[0]);
        area.draw(&PathElement::new(pixels(&clipped), colour)).map_err(draw_error)?;
    }
    Ok(())
}

/// One panel: the view of `clip` at `step`, and its CAM strip.
fn draw_panel(panel: &Area, clip: &Clip, step: usize, dt: f64, seconds: f64, cam_range: f64) -> Result<(), String> {
    let (w, _) = panel.dim_in_pixel();
    let (view, strip) = panel.split_vertically(view_height(w));
    draw_view(&view, clip, step, dt)?;
    draw_strip(&strip, clip, step, seconds, cam_range)
}

fn draw_view(view: &Area, clip: &Clip, step: usize, dt: f64) -> Result<(), String> {
    let (w, h) = view.dim_in_pixel();
    let record = &clip.trace[step];
    let base = [record.q[0], record.q[1], record.q[2]];
    let camera = Camera::following(base, w as f64, h as f64);
    // Ground: a square around the target, then grid lines every 0.5 m (they slide as the robot walks).
    let (tx, ty) = (camera.target[0], camera.target[1]);
    let reach = 1.5;
    let ground: Vec<(f64, f64)> = [[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]]
        .iter()
        .map(|s| camera.project(&[tx + s[0] * reach, ty + s[1] * reach, 0.0]))
        .collect();
    fill_polygon(view, &ground, GROUND)?;
    // Markers every 0.5 m on the ground (they slide as the robot walks; lines would change ten times the pixels).
    let spacing = 0.5;
    let (mut gx, dot) = (((tx - reach) / spacing).ceil() * spacing, (w as f64 / 180.0).max(1.0));
    while gx <= tx + reach {
        let mut gy = ((ty - reach) / spacing).ceil() * spacing;
        while gy <= ty + reach {
            let (x, y) = camera.project(&[gx, gy, 0.0]);
            let cross = [
                (x - 2.0 * dot, y - dot),
                (x + 2.0 * dot, y - dot),
                (x + 2.0 * dot, y + dot),
                (x - 2.0 * dot, y + dot),
            ];
            fill_polygon(view, &cross, GRID)?;
            gy += spacing;
        }
        gx += spacing;
    }
    // Shadows straight down, then the shapes far to near.
    let shapes = placed_shapes(&record.q);
    for p in &shapes {
        let shadow: Vec<(f64, f64)> =
            outline_points(p, 16).iter().map(|x| camera.project(&[x[0], x[1], 0.0])).collect();
        fill_polygon(view, &convex_hull(shadow), SHADOW)?;
    }
    let mut order: Vec<&PlacedShape> = shapes.iter().collect();
    order.sort_by(|a, b| {
        camera.depth(&a.center).partial_cmp(&camera.depth(&b.center)).unwrap_or(std::cmp::Ordering::Equal)
    });
    for p in order {
        draw_shape(view, &camera, p)?;
    }
    // Text: label, time and command, falls so far; a banner for 0.5 s after a fall.
    const TEXT: RGBColor = RGBColor(40, 40, 40);
    let font = |size: u32, colour: &'static RGBColor| TextStyle::from((FONT_NAME, size).into_font()).color(colour);
    let size = (w / 26).max(9);
    let c = record.command;
    let falls = clip.trace[..=step].iter().filter(|r| r.fell).count();
    let lines = [
        clip.label.clone(),
        format!("t = {:.2} s   falls: {falls}", record.time),
        format!("command vx {:.2} vy {:.2} m/s, ωz {:.2} rad/s", c[0], c[1], c[2]),
    ];
    for (i, line) in lines.iter().enumerate() {
        let s = if i == 0 { font(size + 2, &BLACK) } else { font(size, &TEXT) };
        view.draw_text(line, &s, (6, 4 + i as i32 * (size as i32 + 5))).map_err(draw_error)?;
    }
    let recent = (0..=step).rev().take_while(|&k| (step - k) as f64 * dt < 0.5).any(|k| clip.trace[k].fell);
    if recent {
        let banner = [
            (0.0, h as f64 - 4.0 - 1.8 * size as f64),
            (w as f64, h as f64 - 4.0 - 1.8 * size as f64),
            (w as f64, h as f64 - 2.0),
            (0.0, h as f64 - 2.0),
        ];
        fill_polygon(view, &banner, FALL_COLOUR)?;
        view.draw_text(
            "FALL: terminated, robot reset",
            &font(size + 1, &WHITE),
            (6, h as i32 - 2 - (1.6 * size as f64) as i32),
        )
        .map_err(draw_error)?;
    }
    Ok(())
}

/// A shape: a box as its visible faces, shaded by their direction; a cylinder as its outline with the visible end
/// cap lighter; a sphere as its outline.
fn draw_shape(view: &Area, camera: &Camera, p: &PlacedShape) -> Result<(), String> {
    let colour = LIMB_COLOURS[p.limb.index()];
    let light = [0.3, -0.5, 0.8];
    let n_light = dot(&light, &light).sqrt();
    let lit = |n: &[f64; 3]| 0.6 + 0.4 * (dot(n, &light) / n_light).max(0.0);
    match p.shape.geometry {
        CollisionGeometry::Box { half_extents: h } => {
            for axis in 0..3 {
                for sign in [-1.0, 1.0] {
                    let a = p.axis(axis);
                    let normal = [sign * a[0], sign * a[1], sign * a[2]];
                    if dot(&normal, &camera.eye) <= 0.0 {
                        continue;
                    }
                    let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
                    let face: Vec<(f64, f64)> = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
                        .iter()
                        .map(|&(su, sv)| {
                            let mut x = [0.0; 3];
                            x[axis] = sign * h[axis];
                            x[u] = su * h[u];
                            x[v] = sv * h[v];
                            camera.project(&p.to_world(x))
                        })
                        .collect();
                    fill_polygon(view, &face, shade(colour, lit(&normal)))?;
                    outline_polygon(view, &face, shade(colour, 0.55))?;
                }
            }
        }
        CollisionGeometry::Cylinder { radius, half_length } => {
            let outline: Vec<(f64, f64)> = outline_points(p, 20).iter().map(|x| camera.project(x)).collect();
            let hull = convex_hull(outline);
            let side = p.axis(0);
            fill_polygon(view, &hull, shade(colour, lit(&side).max(0.8)))?;
            outline_polygon(view, &hull, shade(colour, 0.55))?;
            let axis = p.axis(2);
            let towards = dot(&axis, &camera.eye);
            let z = if towards >= 0.0 { half_length } else { -half_length };
            let cap: Vec<(f64, f64)> = rim_points(p, radius, z, 20).iter().map(|x| camera.project(x)).collect();
            fill_polygon(view, &cap, lighten(colour, 0.35))?;
        }
        CollisionGeometry::Sphere { .. } => {
            let outline: Vec<(f64, f64)> = outline_points(p, 16).iter().map(|x| camera.project(x)).collect();
            let hull = convex_hull(outline);
            fill_polygon(view, &hull, colour)?;
            outline_polygon(view, &hull, shade(colour, 0.55))?;
        }
    }
    Ok(())
}

/// The CAM strip: world-z CAM of base, legs and arms over the whole rollout, falls as red lines, a cursor now.
fn draw_strip(strip: &Area, clip: &Clip, step: usize, seconds: f64, range: f64) -> Result<(), String> {
    let (w, _) = strip.dim_in_pixel();
    let size = (w / 30).max(8);
    let font = (FONT_NAME, size).into_font();
    let mut chart = ChartBuilder::on(strip)
        .margin_left(4)
        .margin_right(8)
        .margin_top(size + 4)
        .margin_bottom(2)
        .x_label_area_size(size + 6)
        .y_label_area_size(3 * size)
        .build_cartesian_2d(0.0..seconds, -range..range)
        .map_err(draw_error)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_labels(6)
        .y_labels(3)
        .label_style(font.clone())
        .x_label_formatter(&|x| if seconds > 5.0 { format!("{x:.0} s") } else { format!("{x:.1} s") })
        .y_label_formatter(&|y| format!("{y:.1}"))
        .draw()
        .map_err(draw_error)?;
    for r in clip.trace.iter().filter(|r| r.fell) {
        chart
            .draw_series(std::iter::once(PathElement::new(vec![(r.time, -range), (r.time, range)], FALL_COLOUR)))
            .map_err(draw_error)?;
    }
    for limb in [Limb::Base, Limb::Legs, Limb::Arms] {
        let points = clip.trace.iter().map(|r| (r.time, r.cam_z[limb.index()])).filter(|p| p.1.is_finite());
        chart.draw_series(LineSeries::new(points, LIMB_COLOURS[limb.index()].stroke_width(1))).map_err(draw_error)?;
    }
    let now = clip.trace[step].time.min(seconds);
    chart
        .draw_series(std::iter::once(PathElement::new(vec![(now, -range), (now, range)], BLACK.stroke_width(1))))
        .map_err(draw_error)?;
    // Title with a colour key.
    let title = TextStyle::from(font).color(&BLACK);
    strip.draw_text("CAM z [kg·m²/s]:", &title, (4, 2)).map_err(draw_error)?;
    let mut x = 4 + (size as i32) * 8;
    for (name, colour) in ["base", "legs", "arms"].iter().zip(LIMB_COLOURS) {
        strip
            .draw_text(name, &TextStyle::from((FONT_NAME, size).into_font()).color(&colour), (x, 2))
            .map_err(draw_error)?;
        x += (size as i32) * 3;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fps_must_divide_the_policy_rate_and_100() {
        assert_eq!(frame_stride(25, 0.02), Ok(2));
        assert_eq!(frame_stride(50, 0.02), Ok(1));
        assert_eq!(frame_stride(10, 0.02), Ok(5));
        for bad in [0, 3, 30, 100] {
            let e = frame_stride(bad, 0.02).unwrap_err();
            assert!(e.contains(&format!("--fps {bad}")) && e.contains("1, 2, 5, 10, 25, 50"), "{e}");
        }
    }

    #[test]
    fn hull_and_clip() {
        let square = vec![(0.0, 0.0), (2.0, 0.0), (2.0, 2.0), (0.0, 2.0), (1.0, 1.0)];
        let hull = convex_hull(square);
        assert_eq!(hull.len(), 4);
        assert!(!hull.contains(&(1.0, 1.0)));
        let clipped = clip_polygon(&hull, 1.0, 1.0);
        let area = |p: &[(f64, f64)]| {
            (0..p.len()).map(|i| p[i].0 * p[(i + 1) % p.len()].1 - p[(i + 1) % p.len()].0 * p[i].1).sum::<f64>().abs()
                / 2.0
        };
        assert!((area(&clipped) - 1.0).abs() < 1e-12, "{clipped:?}");
        assert!(clip_polygon(&[(5.0, 5.0), (6.0, 5.0), (6.0, 6.0)], 1.0, 1.0).is_empty());
    }

    #[test]
    fn the_camera_keeps_the_base_in_the_middle_and_up_up() {
        let cam = Camera::following([3.0, -1.0, 0.6], 360.0, 270.0);
        let (x, _) = cam.project(&[3.0, -1.0, 0.6]);
        assert!((x - 180.0).abs() < 1e-9);
        let (_, y_low) = cam.project(&[3.0, -1.0, 0.0]);
        let (_, y_high) = cam.project(&[3.0, -1.0, 1.0]);
        assert!(y_high < y_low, "higher points are higher in the image");
    }
}
