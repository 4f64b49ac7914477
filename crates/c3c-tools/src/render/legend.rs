//! The legend beside the drawing: the step kinds, the heights, the plan's steps.

use super::*;

/// The legend's rows, top to bottom.
pub(super) struct Legend {
    pub(super) x: f64,
    pub(super) y: f64,
    pub(super) g: Group,
}

impl Legend {
    pub(super) fn header(&mut self, t: &str) {
        self.g.append(
            text(t)
                .set("x", n(self.x))
                .set("y", n(self.y + 4.0))
                .set("font-size", 13)
                .set("font-weight", "bold"),
        );
        self.y += ROW;
    }
    pub(super) fn gap(&mut self) {
        self.y += 8.0;
    }
    /// The text of a row, after its symbol; moves to the next row.
    pub(super) fn entry(&mut self, t: &str) {
        self.g
            .append(text(t).set("x", n(self.x + 32.0)).set("y", n(self.y + 4.0)));
        self.y += ROW;
    }
    pub(super) fn note(&mut self, t: &str) {
        self.g.append(
            text(t)
                .set("x", n(self.x + 32.0))
                .set("y", n(self.y + 4.0))
                .set("font-size", 11)
                .set("fill", "#5c636a"),
        );
        self.y += ROW;
    }
    pub(super) fn swatch(
        &mut self,
        fill: &str,
        stroke: &str,
        sw: f64,
        dash: Option<&str>,
        opacity: f64,
    ) {
        let mut r = Rectangle::new()
            .set("x", n(self.x))
            .set("y", n(self.y - 7.0))
            .set("width", 22)
            .set("height", 14)
            .set("fill", fill)
            .set("fill-opacity", n(opacity))
            .set("stroke", stroke)
            .set("stroke-width", n(sw));
        if let Some(d) = dash {
            r = r.set("stroke-dasharray", d);
        }
        self.g.append(r);
    }
    pub(super) fn arrow(&mut self, kind: Kind, curve: bool) {
        let (x, y) = (self.x, self.y);
        let p = if curve {
            path(format!(
                "M{} {} Q{} {} {} {}",
                n(x),
                n(y + 5.0),
                n(x + 11.0),
                n(y - 9.0),
                n(x + 21.0),
                n(y + 4.0)
            ))
            .set("stroke-dasharray", "5 2.5")
        } else {
            path(format!("M{} {} L{} {}", n(x), n(y), n(x + 20.0), n(y)))
        };
        self.g.append(
            p.set("fill", "none")
                .set("stroke", kind.color())
                .set("stroke-width", 2)
                .set("marker-end", kind.marker()),
        );
    }
    pub(super) fn diamond(&mut self, x: f64, filled: bool) {
        let y = self.y;
        self.g.append(
            path(format!(
                "M{} {} L{} {} L{} {} L{} {} Z",
                n(x + 5.0),
                n(y),
                n(x),
                n(y - 5.0),
                n(x - 5.0),
                n(y),
                n(x),
                n(y + 5.0)
            ))
            .set("fill", if filled { C_HAND } else { "white" })
            .set("stroke", C_HAND)
            .set("stroke-width", 1.5),
        );
    }
}
