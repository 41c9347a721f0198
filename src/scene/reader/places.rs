//! A scene's `[[location]]` and `[[uav]]` tables.

use super::Reader;
use crate::scene::error::SceneError;
use crate::scene::{Location, LocationKind, MAX_FLEET, Uav};
use nalgebra::Vector3;
use serde::Deserialize;
use std::collections::{HashMap, HashSet};
use toml::Spanned;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawLocation {
    id: Spanned<u32>,
    kind: Spanned<String>,
    position: Spanned<[f64; 3]>,
    area: Option<Spanned<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawUav {
    pub(super) name: Spanned<String>,
    home: Spanned<u32>,
    payload: Spanned<f64>,
    speed: Spanned<f64>,
    battery: Spanned<f64>,
}

impl Reader<'_> {
    pub(super) fn locations(&self, raw: Vec<RawLocation>) -> Result<Vec<Location>, SceneError> {
        let mut seen = HashMap::new();
        let mut out = Vec::with_capacity(raw.len());
        for l in raw {
            let kind = match l.kind.get_ref().as_str() {
                "stock" => LocationKind::Stock,
                "assembly" => LocationKind::Assembly,
                "home" => LocationKind::Home,
                other => {
                    return self.err(
                        l.kind.span(),
                        format!(
                            "unknown location kind `{other}` (expected stock, assembly or home)"
                        ),
                    );
                }
            };
            if seen.insert(*l.id.get_ref(), ()).is_some() {
                return self.err(
                    l.id.span(),
                    format!("location {} is defined twice", l.id.get_ref()),
                );
            }
            let position = self.vector(&l.position, "position")?;
            if let Some(a) = &l.area {
                self.check_name("area", a.get_ref(), a.span())?;
            }
            out.push(Location {
                id: *l.id.get_ref(),
                kind,
                position: Vector3::from(position),
                area: l.area.map(Spanned::into_inner),
            });
        }
        Ok(out)
    }

    pub(super) fn location_ref(
        &self,
        id: &Spanned<u32>,
        kinds: &HashMap<u32, LocationKind>,
        want: LocationKind,
        what: &str,
    ) -> Result<u32, SceneError> {
        match kinds.get(id.get_ref()) {
            None => self.err(
                id.span(),
                format!(
                    "{what} refers to location {}, which is not defined",
                    id.get_ref()
                ),
            ),
            Some(k) if *k != want => self.err(
                id.span(),
                format!(
                    "{what} refers to location {}, which is a {k:?} location, not a {want:?} one",
                    id.get_ref()
                ),
            ),
            Some(_) => Ok(*id.get_ref()),
        }
    }

    pub(super) fn uavs(
        &self,
        raw: Vec<RawUav>,
        kinds: &HashMap<u32, LocationKind>,
    ) -> Result<Vec<Uav>, SceneError> {
        if let Some(u) = raw.get(MAX_FLEET) {
            let code = "aerie::scene::too_many_uavs";
            return self.too_many(code, u.name.span(), "UAVs", MAX_FLEET);
        }
        let mut out: Vec<Uav> = Vec::with_capacity(raw.len());
        let mut names = HashSet::with_capacity(raw.len());
        for u in raw {
            self.check_name("UAV", u.name.get_ref(), u.name.span())?;
            if !names.insert(u.name.get_ref().clone()) {
                return self.err(
                    u.name.span(),
                    format!("UAV `{}` is defined twice", u.name.get_ref()),
                );
            }
            out.push(Uav {
                home: self.location_ref(
                    &u.home,
                    kinds,
                    LocationKind::Home,
                    &format!("UAV `{}`", u.name.get_ref()),
                )?,
                payload: self.number(&u.payload, "payload", 1e-6, 1e6)?,
                speed: self.number(&u.speed, "speed", 1e-6, 1e4)?,
                battery: self.number(&u.battery, "battery", 0.0, 1e12)?,
                name: u.name.into_inner(),
            });
        }
        Ok(out)
    }
}
