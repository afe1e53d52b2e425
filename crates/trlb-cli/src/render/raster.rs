//! PNG and animated GIF: the SVG of [`trlb_render`] rasterised with resvg.

use std::f64::consts::PI;

use resvg::{tiny_skia, usvg};
use trlb::{Action, Instance, Pose};

use trlb_render::{self as svg, Look, Moving, State};

/// Rasterises an SVG document at its own size (opaque: every document paints a background).
fn rasterise(svg_text: &str) -> Result<tiny_skia::Pixmap, String> {
    let tree = usvg::Tree::from_str(svg_text, &usvg::Options::default())
        .map_err(|e| format!("rendered SVG does not parse (a bug): {e}"))?;
    let size = tree.size().to_int_size();
    let mut pixmap = tiny_skia::Pixmap::new(size.width(), size.height())
        .ok_or_else(|| format!("cannot allocate a {}x{} picture", size.width(), size.height()))?;
    resvg::render(&tree, tiny_skia::Transform::default(), &mut pixmap.as_mut());
    Ok(pixmap)
}

/// A PNG file of the SVG document.
pub(crate) fn png(svg_text: &str) -> Result<Vec<u8>, String> {
    rasterise(svg_text)?
        .encode_png()
        .map_err(|e| format!("PNG encoding failed: {e}"))
}

/// An encoded GIF and what it holds.
pub(crate) struct Gif {
    /// The file's bytes.
    pub bytes: Vec<u8>,
    /// Number of frames.
    pub frames: usize,
    /// Frame size in pixels.
    pub width: u32,
    pub height: u32,
}

/// Frame delays in hundredths of a second.
const DELAY_FIRST: u16 = 80;
const DELAY_MOTION: u16 = 5;
const DELAY_LANDED: u16 = 15;
const DELAY_LAST: u16 = 200;

/// Where the object of an action is at time `t` in [0, 1]: it lifts during the first fifth,
/// travels (eased, turning the short way round) during the middle, lands during the last fifth.
/// Returns the pose and the lift in [0, 1].
pub(crate) fn in_flight(from: Pose, to: Pose, t: f64) -> (Pose, f64) {
    const PHASE: f64 = 0.2;
    let lift = (t / PHASE).min((1.0 - t) / PHASE).clamp(0.0, 1.0);
    let u = ((t - PHASE) / (1.0 - 2.0 * PHASE)).clamp(0.0, 1.0);
    let u = u * u * (3.0 - 2.0 * u);
    let mut dt = (to.theta - from.theta).rem_euclid(2.0 * PI);
    if dt > PI {
        dt -= 2.0 * PI;
    }
    let pose = Pose::new(
        from.x + u * (to.x - from.x),
        from.y + u * (to.y - from.y),
        from.theta + u * dt,
    );
    (pose, lift)
}

/// The plan animated: one frame of the start, then `per_action` frames for each action (the
/// last of them shows the object landed), so `1 + actions x per_action` frames in all.
/// Shows a progress bar on standard error when it is a terminal (hidden otherwise).
pub(crate) fn animate(
    inst: &Instance,
    actions: &[Action],
    width: u32,
    per_action: usize,
) -> Result<Gif, String> {
    let look = Look::new(inst);
    let n = actions.len();
    let mut state = State::start(inst);
    let first = rasterise(&svg::frame_svg(inst, &look, &state, 0, n, None, width))?;
    let (w, h) = (first.width(), first.height());
    let mut bytes = Vec::new();
    let mut out = FrameWriter::new(&mut bytes, (w, h), 1 + n * per_action)?;
    out.emit(first, if n == 0 { DELAY_LAST } else { DELAY_FIRST })?;
    for (k, a) in actions.iter().enumerate() {
        let from = state.poses[a.object];
        for j in 1..per_action {
            let (pose, lift) = in_flight(from, a.to, j as f64 / per_action as f64);
            let moving = Moving {
                object: a.object,
                pose,
                lift,
                to: a.to,
                kind: a.kind,
            };
            let svg_text = svg::frame_svg(inst, &look, &state, k, n, Some(moving), width);
            out.emit(rasterise(&svg_text)?, DELAY_MOTION)?;
        }
        state.apply(a);
        let svg_text = svg::frame_svg(inst, &look, &state, k + 1, n, None, width);
        out.emit(
            rasterise(&svg_text)?,
            if k + 1 == n { DELAY_LAST } else { DELAY_LANDED },
        )?;
    }
    let frames = out.finish();
    Ok(Gif {
        bytes,
        frames,
        width: w,
        height: h,
    })
}

/// Writes the frames of one GIF, each as the rectangle that changed since the previous
/// frame, and counts them on a progress bar.
struct FrameWriter<'a> {
    enc: gif::Encoder<&'a mut Vec<u8>>,
    /// The previous frame's RGBA pixels.
    previous: Option<Vec<u8>>,
    size: (u32, u32),
    frames: usize,
    bar: indicatif::ProgressBar,
}

impl<'a> FrameWriter<'a> {
    /// A looping GIF of `size` frames into `bytes`, `total` frames expected (for the bar).
    fn new(bytes: &'a mut Vec<u8>, size: (u32, u32), total: usize) -> Result<Self, String> {
        let (w, h) = size;
        let (w16, h16) = match (u16::try_from(w), u16::try_from(h)) {
            (Ok(a), Ok(b)) => (a, b),
            _ => return Err(format!("a {w}x{h} frame is too large for GIF")),
        };
        let bar = indicatif::ProgressBar::with_draw_target(
            Some(total as u64),
            indicatif::ProgressDrawTarget::stderr(),
        );
        if let Ok(style) = indicatif::ProgressStyle::with_template(
            "{bar:30} {pos}/{len} GIF frames  {elapsed_precise} (eta {eta})",
        ) {
            bar.set_style(style);
        }
        let mut enc = gif::Encoder::new(bytes, w16, h16, &[]).map_err(|e| e.to_string())?;
        enc.set_repeat(gif::Repeat::Infinite).map_err(|e| e.to_string())?;
        Ok(FrameWriter {
            enc,
            previous: None,
            size,
            frames: 0,
            bar,
        })
    }

    /// Appends `pixmap`, shown for `delay` hundredths of a second.
    fn emit(&mut self, pixmap: tiny_skia::Pixmap, delay: u16) -> Result<(), String> {
        let (w, h) = self.size;
        if (pixmap.width(), pixmap.height()) != (w, h) {
            return Err("frames differ in size (a bug)".to_string());
        }
        // Opaque pixels: premultiplied RGBA equals straight RGBA.
        let rgba = pixmap.take();
        // Only the rectangle that changed is encoded, over the kept previous frame: an
        // action moves one object, so files and quantisation time shrink many times.
        let (x0, y0, x1, y1) = match &self.previous {
            None => (0, 0, w, h),
            Some(prev) => changed_box(prev, &rgba, w, h).unwrap_or((0, 0, 1, 1)),
        };
        let mut sub = crop(&rgba, w, (x0, y0, x1, y1));
        let mut frame = gif::Frame::from_rgba_speed((x1 - x0) as u16, (y1 - y0) as u16, &mut sub, 10);
        frame.left = x0 as u16;
        frame.top = y0 as u16;
        frame.dispose = gif::DisposalMethod::Keep;
        frame.delay = delay;
        self.enc.write_frame(&frame).map_err(|e| e.to_string())?;
        self.previous = Some(rgba);
        self.frames += 1;
        self.bar.inc(1);
        Ok(())
    }

    /// Ends the file (the encoder writes the trailer when dropped); returns the frame count.
    fn finish(self) -> usize {
        self.bar.finish_and_clear();
        self.frames
    }
}

/// The smallest box `(x0, y0, x1, y1)` (end exclusive) holding every pixel that differs
/// between two RGBA pictures `w` x `h`; `None` when they are equal.
fn changed_box(a: &[u8], b: &[u8], w: u32, h: u32) -> Option<(u32, u32, u32, u32)> {
    let (w, h) = (w as usize, h as usize);
    let mut bx: Option<(usize, usize, usize, usize)> = None;
    for y in 0..h {
        let row = y * w * 4..(y + 1) * w * 4;
        let (ra, rb) = (&a[row.clone()], &b[row]);
        if ra == rb {
            continue;
        }
        let first = (0..w)
            .find(|&x| ra[x * 4..x * 4 + 4] != rb[x * 4..x * 4 + 4])
            .unwrap_or(0);
        let last = (0..w)
            .rev()
            .find(|&x| ra[x * 4..x * 4 + 4] != rb[x * 4..x * 4 + 4])
            .unwrap_or(w - 1);
        bx = Some(match bx {
            None => (first, y, last, y),
            Some((x0, y0, x1, _)) => (x0.min(first), y0, x1.max(last), y),
        });
    }
    bx.map(|(x0, y0, x1, y1)| (x0 as u32, y0 as u32, x1 as u32 + 1, y1 as u32 + 1))
}

/// The RGBA pixels of box `(x0, y0, x1, y1)` of a picture `w` pixels wide.
fn crop(rgba: &[u8], w: u32, (x0, y0, x1, y1): (u32, u32, u32, u32)) -> Vec<u8> {
    let mut out = Vec::with_capacity(((x1 - x0) * (y1 - y0) * 4) as usize);
    for y in y0..y1 {
        let start = ((y * w + x0) * 4) as usize;
        out.extend_from_slice(&rgba[start..start + ((x1 - x0) * 4) as usize]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn changed_box_bounds_exactly_the_differing_pixels() {
        let (w, h) = (5u32, 4u32);
        let a = vec![0u8; (w * h * 4) as usize];
        assert_eq!(changed_box(&a, &a, w, h), None);
        let mut b = a.clone();
        b[((w + 3) * 4) as usize] = 9;
        b[((2 * w + 1) * 4 + 2) as usize] = 9;
        assert_eq!(changed_box(&a, &b, w, h), Some((1, 1, 4, 3)));
        assert_eq!(crop(&b, w, (1, 1, 4, 3)).len(), 3 * 2 * 4);
        assert_eq!(crop(&b, w, (3, 1, 4, 2)), vec![9, 0, 0, 0]);
    }

    #[test]
    fn flight_lifts_travels_and_lands_the_short_way_round() {
        let from = Pose::new(0.0, 0.0, 0.1);
        let to = Pose::new(10.0, 4.0, 2.0 * PI - 0.1);
        let (p, lift) = in_flight(from, to, 0.0);
        assert_eq!((p, lift), (from, 0.0));
        let (p, lift) = in_flight(from, to, 0.1);
        assert_eq!((p.x, lift), (0.0, 0.5));
        let (p, lift) = in_flight(from, to, 0.5);
        assert_eq!(lift, 1.0);
        assert!((p.x - 5.0).abs() < 1e-9 && (p.theta - 0.0).abs() < 1e-9, "{p:?}");
        let (p, lift) = in_flight(from, to, 1.0);
        assert_eq!(lift, 0.0);
        assert!(
            (p.x - 10.0).abs() < 1e-12 && (p.theta + 0.1).abs() < 1e-12,
            "{p:?}"
        );
    }
}
