//! The text after `deforma study --help`.

use std::fmt::Write as _;

use deforma::study::STUDIES;

/// The text after `deforma study --help`: the named studies and their defaults.
pub fn help() -> String {
    let mut s = String::from("Named studies (default values; overrides every run gets):\n");
    for d in STUDIES {
        let fixed = if d.fixed.is_empty() {
            String::new()
        } else {
            format!(" [--set {}]", d.fixed.join(" --set "))
        };
        let _ = writeln!(
            s,
            "  {:<12} {} = {}{fixed}",
            d.name,
            d.key,
            d.defaults.join(",")
        );
        let _ = writeln!(s, "               {}", d.about);
    }
    s.push_str(
        "\nEach row: outcome (bounced | caught | passed_through | not_reached | error), max deflection (units), \
         max contact springs at once, springs broken, rest time (s; none if the net never rests).\n\
         Examples:\n  deforma study ball-speed\n  deforma study damping --values 0,2,8 --out damping\n  \
         deforma study --key contact.stiffness --values 100,500,2000 --json\n",
    );
    s
}
