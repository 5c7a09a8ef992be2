//! Shared setup for the benches: the shipped presets, read from the package's data file so the
//! benches measure exactly what users get.
#![allow(dead_code)]

use bowlcore::{Lane, OilPattern, Zone};

const PATTERNS_JSON: &str = include_str!("../python/bowlcore/data/patterns.json");

/// The preset `name` (`flat`, `short`, `long`) from `patterns.json`.
pub fn preset(name: &str, lane: &Lane) -> OilPattern {
    let start = PATTERNS_JSON.find(&format!("\"{name}\": {{")).unwrap_or_else(|| panic!("no preset {name}"));
    let body = &PATTERNS_JSON[start..];
    let dry = number_after(body, "\"dry_mu\":");
    let zstart = body.find("\"zones\":").expect("zones") + "\"zones\":".len();
    let mut depth = 0;
    let mut end = zstart;
    for (i, c) in body[zstart..].char_indices() {
        match c {
            '[' => depth += 1,
            ']' => {
                depth -= 1;
                if depth == 0 {
                    end = zstart + i;
                    break;
                }
            }
            _ => {}
        }
    }
    let zones: Vec<Zone> = body[zstart..end]
        .split(']')
        .filter_map(|chunk| {
            let nums: Vec<f64> = chunk
                .split(|c: char| c == '[' || c == ',' || c.is_whitespace())
                .filter(|t| !t.is_empty())
                .map(|t| t.parse().unwrap())
                .collect();
            (nums.len() == 5).then(|| Zone {
                first_board: nums[0] as u32,
                last_board: nums[1] as u32,
                start_ft: nums[2],
                end_ft: nums[3],
                mu: nums[4],
            })
        })
        .collect();
    OilPattern::from_zones(name, &zones, dry, lane).unwrap()
}

fn number_after(s: &str, key: &str) -> f64 {
    let i = s.find(key).expect("key") + key.len();
    s[i..].trim_start().split([',', '\n']).next().unwrap().trim().parse().unwrap()
}
