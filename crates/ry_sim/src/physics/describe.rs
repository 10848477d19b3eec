//! The physics scene as text: what the engine made of a configuration, link by link (its
//! kind, joint, limits, mass and simulated shapes). `Simulation(C, physx, verbose=1)` and
//! a simulated `BotOp` with `botsim/verbose` ≥ 1 print it when they start, where
//! robotic's physx engine logs how it builds its scene; the wording is robotic_rs's own.

use super::scene::{Link, LinkKind, Scene};
use ry_kin::Config;

/// Every line starts with this, so that scripts (and the notebook runner) can tell the
/// engine's notices from a program's output.
pub const PREFIX: &str = "-- robotic_rs physics:";

impl Scene {
    /// One line per link in the order the engine adds them (an articulation's links,
    /// indented, after its base), then the driven joints and the free bodies.
    #[must_use]
    pub fn describe(&self, config: &Config) -> String {
        let mut out = format!(
            "{PREFIX} building the scene of {} links (rapier)\n",
            self.links.len()
        );
        for link in &self.links {
            out.push_str(&link_line(link, config));
            out.push('\n');
        }
        let names = |kind: LinkKind| -> Vec<&str> {
            self.links
                .iter()
                .filter(|l| l.kind == kind)
                .map(|l| l.name.as_str())
                .collect()
        };
        out.push_str(&format!(
            "{PREFIX} driven joints [{}]; free bodies [{}]\n",
            names(LinkKind::Articulated).join(", "),
            names(LinkKind::Dynamic).join(", ")
        ));
        out
    }
}

fn link_line(link: &Link, config: &Config) -> String {
    let shapes: Vec<&str> = link
        .shapes
        .iter()
        .filter_map(|s| config.frames().get(s.frame.0).map(|f| f.name.as_str()))
        .collect();
    let shapes = format!("shapes [{}]", shapes.join(", "));
    let mass = link
        .mass
        .as_ref()
        .map(|m| format!(" mass {:.6} kg", m.mass))
        .unwrap_or_default();
    match link.kind {
        LinkKind::Static => format!("{PREFIX} link '{}' static, {shapes}", link.name),
        LinkKind::Dynamic => format!("{PREFIX} link '{}' dynamic,{mass}, {shapes}", link.name),
        LinkKind::Base => format!(
            "{PREFIX} articulation on the fixed base '{}' (no gravity, no self-collisions), {shapes}",
            link.name
        ),
        LinkKind::Articulated => {
            let joint = config
                .frames()
                .get(link.frame.0)
                .and_then(|f| f.joint.as_ref())
                .map_or_else(|| "none".to_string(), |j| j.kind.name());
            let limits: Vec<String> = link
                .dofs
                .iter()
                .flat_map(|d| d.limits.iter())
                .map(|l| l.map_or_else(|| "free".to_string(), |(lo, hi)| format!("[{lo}, {hi}]")))
                .collect();
            format!(
                "{PREFIX}   link '{}' joint {joint} limits {},{mass}, {shapes}",
                link.name,
                limits.join(" ")
            )
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_robot_on_a_table_with_a_box_reads_link_by_link() {
        let mut c = ry_kin::Config::new();
        c.add_str(
            "world {}\n\
             table (world) { Q: [0 0 .6], shape: box, size: [2 2 .1], contact: 1 }\n\
             base (world) { joint: rigid, shape: box, size: [.1 .1 .1] }\n\
             arm (base) { joint: hingeZ, limits: [-1 2], shape: capsule, size: [.3 .05], mass: 1 }\n\
             box { X: [.3 0 1], shape: box, size: [.1 .1 .1], mass: .2, contact: 1 }\n",
            None,
            "",
        )
        .unwrap();
        let scene = Scene::new(&mut c).unwrap();
        let text = scene.describe(&c);
        let lines: Vec<&str> = text.lines().collect();
        assert!(lines.iter().all(|l| l.starts_with(PREFIX)), "{text}");
        assert!(text.contains("link 'world' static, shapes [table]"), "{text}");
        assert!(text.contains("fixed base 'base'"), "{text}");
        assert!(
            text.contains("link 'arm' joint hingeZ limits [-1, 2], mass 1.000000 kg, shapes [arm]"),
            "{text}"
        );
        assert!(
            text.contains("link 'box' dynamic, mass 0.200000 kg, shapes [box]"),
            "{text}"
        );
        assert!(
            text.ends_with("driven joints [arm]; free bodies [box]\n"),
            "{text}"
        );
    }
}
