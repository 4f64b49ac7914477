//! The world-to-page view and label placement (labels avoid each other and the drawing).

use super::*;

/// World to page mapping.
pub(super) struct View {
    pub(super) scale: f64,
    pub(super) x0: f64,
    pub(super) y1: f64,
    pub(super) left: f64,
    pub(super) top: f64,
    pub(super) width: f64,
    pub(super) height: f64,
}

impl View {
    pub(super) fn px(&self, p: Point) -> (f64, f64) {
        (
            self.left + (p[0] - self.x0) * self.scale,
            self.top + (self.y1 - p[1]) * self.scale,
        )
    }
    /// World length of `px` pixels.
    pub(super) fn u(&self, px: f64) -> f64 {
        px / self.scale
    }
    pub(super) fn transform(&self) -> String {
        format!(
            "matrix({} 0 0 {} {} {})",
            n(self.scale),
            n(-self.scale),
            n(self.left - self.x0 * self.scale),
            n(self.top + self.y1 * self.scale)
        )
    }
}

/// How a label looks.
pub(super) struct Style {
    pub(super) fill: &'static str,
    pub(super) bold: bool,
    pub(super) class: &'static str,
}

/// Greedy label placement: each label takes the first free spot around its anchor.
pub(super) struct Labels {
    pub(super) boxes: Vec<[f64; 4]>,
    pub(super) group: Group,
    pub(super) area: [f64; 4],
}

pub(super) fn overlaps(a: &[f64; 4], b: &[f64; 4]) -> bool {
    a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3]
}

impl Labels {
    pub(super) fn spot(&self, x: f64, y: f64, w: f64, h: f64) -> (f64, f64) {
        const DIRS: [(f64, f64); 8] = [
            (0.0, -1.0),
            (0.0, 1.0),
            (1.0, 0.0),
            (-1.0, 0.0),
            (0.7, -0.7),
            (-0.7, -0.7),
            (0.7, 0.7),
            (-0.7, 0.7),
        ];
        let fits = |cx: f64, cy: f64| {
            let b = [cx - w / 2.0, cy - h / 2.0, cx + w / 2.0, cy + h / 2.0];
            b[0] >= self.area[0]
                && b[2] <= self.area[2]
                && b[1] >= self.area[1]
                && b[3] <= self.area[3]
                && !self.boxes.iter().any(|o| overlaps(o, &b))
        };
        if fits(x, y) {
            return (x, y);
        }
        for ring in 1..=6 {
            let r = ring as f64 * (h * 0.8).max(8.0);
            for (dx, dy) in DIRS {
                let (cx, cy) = (x + dx * r * (w / h).clamp(1.0, 2.5), y + dy * r);
                if fits(cx, cy) {
                    return (cx, cy);
                }
            }
        }
        (x, y)
    }

    pub(super) fn reserve(&mut self, cx: f64, cy: f64, w: f64, h: f64) {
        self.boxes
            .push([cx - w / 2.0, cy - h / 2.0, cx + w / 2.0, cy + h / 2.0]);
    }

    /// A text label centred near (x, y) (page pixels).
    pub(super) fn text(&mut self, x: f64, y: f64, content: &str, style: &Style) {
        let size = LABEL_SIZE;
        let w = 0.62 * size * content.chars().count() as f64 + 4.0;
        let h = size * 1.2;
        let (cx, cy) = self.spot(x, y, w, h);
        self.reserve(cx, cy, w, h);
        let mut t = text(content)
            .set("x", n(cx))
            .set("y", n(cy + 0.36 * size))
            .set("font-size", n(size))
            .set("fill", style.fill)
            .set("class", style.class);
        if style.bold {
            t = t.set("font-weight", "bold");
        }
        self.group.append(t);
    }

    /// A numbered step badge near (x, y).
    pub(super) fn badge(&mut self, x: f64, y: f64, number: usize, color: &str) {
        let label = number.to_string();
        let r = if label.len() > 2 { 10.5 } else { 9.0 };
        let (cx, cy) = self.spot(x, y, 2.0 * r + 2.0, 2.0 * r + 2.0);
        self.reserve(cx, cy, 2.0 * r + 2.0, 2.0 * r + 2.0);
        let g = Group::new()
            .set("class", "step")
            .add(
                Circle::new()
                    .set("cx", n(cx))
                    .set("cy", n(cy))
                    .set("r", n(r))
                    .set("fill", color)
                    .set("stroke", "white")
                    .set("stroke-width", 1.5)
                    .set("paint-order", "normal"),
            )
            .add(
                text(label)
                    .set("x", n(cx))
                    .set("y", n(cy + 3.8))
                    .set("font-size", 10.5)
                    .set("font-weight", "bold")
                    .set("fill", "white")
                    .set("stroke", "none")
                    .set("class", "step-label"),
            );
        self.group.append(g);
    }
}
