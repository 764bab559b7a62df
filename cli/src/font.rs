//! The one font every plot draws its text with.

use plotters::style::FontStyle;

/// Registers the bundled DejaVu Sans (cli/assets, Bitstream Vera licence) as plotters' "sans-serif", once.
pub fn register() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let bytes: &'static [u8] = include_bytes!("../assets/DejaVuSans.ttf");
        if plotters::style::register_font("sans-serif", FontStyle::Normal, bytes).is_err() {
            eprintln!("warning: the bundled font could not be loaded; plots will have no text");
        }
    });
}
