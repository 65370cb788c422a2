//! The one look of every chart: bundled font, palette, grid, padding.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::style::{FontStyle, RGBColor, register_font};

use crate::ReportError;

/// Font family name under which the bundled DejaVu Sans is registered.
pub(crate) const FONT: &str = "sans-serif";

/// DejaVu Sans 2.37 (Debian `fonts-dejavu-core`), licence in `assets/DejaVuSans-LICENSE.txt`.
static DEJAVU_SANS: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

/// Series colours in order; situation A, B, C get the first three everywhere (the seed's
/// Fig. 4 uses black, red and blue for A, B and C; the same here).
pub(crate) const PALETTE: [RGBColor; 8] = [
    RGBColor(20, 20, 20),
    RGBColor(200, 30, 30),
    RGBColor(30, 80, 200),
    RGBColor(0, 140, 70),
    RGBColor(220, 130, 0),
    RGBColor(130, 60, 170),
    RGBColor(0, 150, 170),
    RGBColor(150, 100, 50),
];

pub(crate) const GRID: RGBColor = RGBColor(232, 232, 232);
pub(crate) const AXIS: RGBColor = RGBColor(90, 90, 90);
pub(crate) const MARKER: RGBColor = RGBColor(110, 110, 110);

/// Registers the bundled font once; no system font lookup happens anywhere.
pub(crate) fn ensure_font() -> Result<(), ReportError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok =
        *REGISTERED.get_or_init(|| register_font(FONT, FontStyle::Normal, DEJAVU_SANS).is_ok());
    if ok { Ok(()) } else { Err(ReportError::Font) }
}

/// `<stem>.png` and `<stem>.svg` (appended, so a stem containing dots keeps them).
pub(crate) fn stem_paths(stem: &Path) -> (PathBuf, PathBuf) {
    let mut png = stem.as_os_str().to_owned();
    png.push(".png");
    let mut svg = stem.as_os_str().to_owned();
    svg.push(".svg");
    (PathBuf::from(png), PathBuf::from(svg))
}

/// Pads `[lo, hi]` by 5 % of its span on each side; a flat range becomes `lo ± max(1, |lo|·5 %)`.
pub(crate) fn pad(lo: f64, hi: f64) -> std::ops::Range<f64> {
    let span = hi - lo;
    if span > 0.0 {
        (lo - 0.05 * span)..(hi + 0.05 * span)
    } else {
        let d = (0.05 * lo.abs()).max(1.0);
        (lo - d)..(hi + d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn padding_contains_the_data_and_never_collapses() {
        let r = pad(2.0, 4.0);
        assert!(r.start < 2.0 && r.end > 4.0);
        let flat = pad(5.0, 5.0);
        assert!(flat.end - flat.start >= 2.0);
    }

    #[test]
    fn stems_with_dots_keep_them() {
        let (p, s) = stem_paths(Path::new("out/case1.A"));
        assert_eq!(p, PathBuf::from("out/case1.A.png"));
        assert_eq!(s, PathBuf::from("out/case1.A.svg"));
    }

    #[test]
    fn bundled_font_registers() {
        ensure_font().unwrap();
    }
}
