//! The shipped input files, embedded in the library so that `wheelwear` runs from any folder:
//! vehicles (`vehicles/*.toml`), tracks (`tracks/*.toml`), irregularity records
//! (`irregularities/*.csv`) and studies (`reports/*.toml`), each addressable by name
//! (`y25`, `reference-line`, `reference-line-erri-low`, `quick`) or by its path in the
//! repository (`vehicles/y25.toml`).
//!
//! A built-in lives at a virtual path under [`ROOT`] (`builtin:/tracks/reference-line.toml`), so
//! relative references inside it resolve as they do between the files of the repository: the
//! reference line's `irregularities = "../irregularities/reference-line-erri-low.csv"` becomes
//! `builtin:/irregularities/reference-line-erri-low.csv`. The readers of the library read every
//! input through [`read_to_string`], which serves virtual paths from the embedded set and all
//! other paths from the file system. [`resolve`] turns what a user wrote into such a path: a
//! file that exists always wins over a built-in of the same name.

use std::borrow::Cow;
use std::path::{Component, Path, PathBuf};

/// The first component of every built-in's virtual path.
pub const ROOT: &str = "builtin:";

/// What a built-in file holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A vehicle parameter file (TOML).
    Vehicle,
    /// A track layout file (TOML).
    Track,
    /// A measured-format irregularity record (CSV).
    Irregularity,
    /// A study file (TOML).
    Study,
    /// A published reference table a study's report sets beside its results (CSV).
    Table,
    /// A service profile of `wheelwear life` (TOML).
    Service,
}

impl Kind {
    /// Every kind, in the order `wheelwear list` prints them.
    pub const ALL: [Kind; 6] = [
        Kind::Vehicle,
        Kind::Track,
        Kind::Irregularity,
        Kind::Study,
        Kind::Service,
        Kind::Table,
    ];

    /// The kind's name in messages (`vehicle`, `track`, `irregularity record`, `study`).
    pub fn label(self) -> &'static str {
        match self {
            Kind::Vehicle => "vehicle",
            Kind::Track => "track",
            Kind::Irregularity => "irregularity record",
            Kind::Study => "study",
            Kind::Table => "reference table",
            Kind::Service => "service profile",
        }
    }
}

/// One embedded file.
#[derive(Debug)]
pub struct Builtin {
    /// What it holds.
    pub kind: Kind,
    /// Its name (`y25`): the file stem.
    pub name: &'static str,
    /// Its path in the repository (`vehicles/y25.toml`).
    pub file: &'static str,
    /// One line saying what it is.
    pub description: &'static str,
    /// The file's text.
    pub text: &'static str,
}

impl Builtin {
    /// The virtual path (`builtin:/vehicles/y25.toml`).
    pub fn path(&self) -> PathBuf {
        Path::new(ROOT).join(self.file)
    }
}

macro_rules! builtin {
    ($kind:ident, $name:literal, $file:literal, $description:literal) => {
        Builtin {
            kind: Kind::$kind,
            name: $name,
            file: $file,
            description: $description,
            text: include_str!(concat!("../", $file)),
        }
    };
}

/// Every shipped file.
pub static BUILTINS: &[Builtin] = &[
    builtin!(
        Vehicle,
        "wheelset",
        "vehicles/wheelset.toml",
        "suspended wheelset: the leading axle of a laden Y25 bogie (20 t), linear primary suspension"
    ),
    builtin!(
        Vehicle,
        "y25",
        "vehicles/y25.toml",
        "freight wagon on two Y25 bogies, laden (20 t axle load, 80 t gross), Lenoir-link friction"
    ),
    builtin!(
        Vehicle,
        "y25-tare",
        "vehicles/y25-tare.toml",
        "the same Y25 wagon empty (20 t gross)"
    ),
    builtin!(
        Track,
        "reference-line",
        "tracks/reference-line.toml",
        "1354 m Italian secondary line of the SPEC, 13 segments, 1:40, ERRI-low irregularities"
    ),
    builtin!(
        Track,
        "straight-1km",
        "tracks/straight-1km.toml",
        "1 km of straight track (stability, hunting)"
    ),
    builtin!(
        Track,
        "curve-r500",
        "tracks/curve-r500.toml",
        "left-hand R500 curve, 120 mm cant, 60 m transitions (620 m)"
    ),
    builtin!(
        Irregularity,
        "reference-line-erri-low",
        "irregularities/reference-line-erri-low.csv",
        "ERRI B176 low-level irregularities for the reference line (synthesized, seed 1)"
    ),
    builtin!(
        Irregularity,
        "reference-line-erri-high",
        "irregularities/reference-line-erri-high.csv",
        "ERRI B176 high-level irregularities for the reference line (synthesized, seed 2)"
    ),
    builtin!(
        Study,
        "quick",
        "reports/quick.toml",
        "the default study: closed loop vs method IV, 1:40 and 1:20, with/without irregularities, 1500 km (~30 s)"
    ),
    builtin!(
        Study,
        "paper",
        "reports/paper.toml",
        "the original study's plan: methods I-IV and real-time against the closed loop (36 runs, ~22 min)"
    ),
    builtin!(
        Study,
        "velocity",
        "reports/velocity.toml",
        "wear against running speed: 10, 20, 25, 40 m/s, 13 000 km"
    ),
    builtin!(
        Study,
        "irregularity",
        "reports/irregularity.toml",
        "wear with no, ERRI-low and ERRI-high irregularities, both inclinations, 13 000 km"
    ),
    builtin!(
        Service,
        "network",
        "reports/network.toml",
        "wheel life on a three-case network (reference line 40 m/s, R1000 line 30 m/s, straight 25 m/s), 8-member ensemble"
    ),
    builtin!(
        Table,
        "seed_table4",
        "reports/seed_table4.csv",
        "the seed paper's Table 4: max depth of method IV after 13 000 km, 1:40 and 1:20"
    ),
];

/// A name that neither a file nor a built-in answers to.
#[derive(Debug, thiserror::Error)]
pub enum BuiltinError {
    /// No file and no built-in of that name.
    #[error("no file {spec:?} and no built-in {} of that name (built-in: {known}; see `wheelwear list`)", kind.label())]
    Unknown {
        /// What was asked for.
        kind: Kind,
        /// What the user wrote.
        spec: String,
        /// The built-in names of that kind.
        known: String,
    },
}

/// The built-ins of one kind.
pub fn of_kind(kind: Kind) -> impl Iterator<Item = &'static Builtin> {
    BUILTINS.iter().filter(move |b| b.kind == kind)
}

/// The built-in `kind` called `name`.
pub fn by_name(kind: Kind, name: &str) -> Option<&'static Builtin> {
    of_kind(kind).find(|b| b.name == name)
}

/// True when `path` is a virtual path (starts with [`ROOT`]).
pub fn is_virtual(path: &Path) -> bool {
    matches!(path.components().next(), Some(Component::Normal(c)) if c == ROOT)
}

/// The built-in at a virtual path (`..` and `.` resolved lexically), if any.
pub fn at_path(path: &Path) -> Option<&'static Builtin> {
    if !is_virtual(path) {
        return None;
    }
    let rel = normalize(path.strip_prefix(ROOT).ok()?);
    BUILTINS.iter().find(|b| Path::new(b.file) == rel)
}

/// `..` and `.` removed lexically (a virtual path has no symbolic links).
fn normalize(path: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for c in path.components() {
        match c {
            Component::ParentDir => {
                out.pop();
            }
            Component::CurDir | Component::RootDir | Component::Prefix(_) => {}
            Component::Normal(n) => out.push(n),
        }
    }
    out
}

/// `base.join(rel)`, with a virtual result normalised (`builtin:/tracks/../x` → `builtin:/x`), as
/// a file names the files it refers to.
pub fn join(base: &Path, rel: &str) -> PathBuf {
    let joined = base.join(rel);
    if is_virtual(&joined) {
        Path::new(ROOT).join(normalize(joined.strip_prefix(ROOT).unwrap_or(&joined)))
    } else {
        joined
    }
}

/// Reads an input file: a virtual path from the embedded set, any other path from the disk.
pub fn read_to_string(path: &Path) -> std::io::Result<Cow<'static, str>> {
    if is_virtual(path) {
        return at_path(path).map(|b| Cow::Borrowed(b.text)).ok_or_else(|| {
            std::io::Error::new(std::io::ErrorKind::NotFound, "no such built-in file")
        });
    }
    std::fs::read_to_string(path).map(Cow::Owned)
}

/// Turns what a user wrote (a path or a name) into the path to read, relative to `base` (the
/// folder of the file that names it; empty for the working directory):
/// - a file `base/spec` that exists wins;
/// - inside a built-in (`base` virtual), `spec` resolves among the built-ins;
/// - a bare word (no folder, no extension) is a built-in's name;
/// - a path that matches a built-in's repository path (`vehicles/y25.toml`) is that built-in;
/// - any other path is returned as it is, and its reader reports that it cannot be read.
pub fn resolve(kind: Kind, spec: &str, base: &Path) -> Result<PathBuf, BuiltinError> {
    let candidate = base.join(spec);
    if is_virtual(&candidate) {
        if let Some(b) = at_path(&candidate) {
            return Ok(b.path());
        }
    } else if candidate.exists() {
        return Ok(candidate);
    }
    let bare = !spec.contains(['/', '\\', '.']);
    if bare {
        return by_name(kind, spec)
            .map(Builtin::path)
            .ok_or_else(|| BuiltinError::Unknown {
                kind,
                spec: spec.to_string(),
                known: of_kind(kind).map(|b| b.name).collect::<Vec<_>>().join(", "),
            });
    }
    let rel = normalize(Path::new(spec));
    match of_kind(kind).find(|b| Path::new(b.file) == rel) {
        Some(b) => Ok(b.path()),
        None => Ok(candidate),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every built-in is the repository file it names (the embedding picked the right file), and
    /// names are unique within a kind (a name must address one file).
    #[test]
    fn builtins_are_the_repository_files() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        for b in BUILTINS {
            let text = std::fs::read_to_string(root.join(b.file)).unwrap();
            assert_eq!(text, b.text, "{}", b.file);
            assert_eq!(Path::new(b.file).file_stem().unwrap(), b.name);
            assert_eq!(of_kind(b.kind).filter(|o| o.name == b.name).count(), 1);
        }
    }

    /// A track's relative reference from inside the built-in set lands on the built-in it names,
    /// as between the repository's folders.
    #[test]
    fn references_inside_builtins_resolve_among_builtins() {
        let track = resolve(Kind::Track, "reference-line", Path::new("")).unwrap();
        assert_eq!(track, Path::new("builtin:/tracks/reference-line.toml"));
        let irr = resolve(
            Kind::Irregularity,
            "../irregularities/reference-line-erri-low.csv",
            track.parent().unwrap(),
        )
        .unwrap();
        assert_eq!(
            at_path(&irr).unwrap().name,
            "reference-line-erri-low",
            "{}",
            irr.display()
        );
        assert!(read_to_string(&irr).unwrap().contains("s_m"));
        assert!(read_to_string(Path::new("builtin:/tracks/nothing.toml")).is_err());
    }

    /// Names, repository paths and missing files: a bare unknown word lists the built-ins, an
    /// unknown path is left for its reader to report.
    #[test]
    fn names_paths_and_unknowns() {
        let empty = tempfile::tempdir().unwrap();
        let base = empty.path();
        let y25 = resolve(Kind::Vehicle, "vehicles/y25.toml", base).unwrap();
        assert_eq!(y25, Path::new("builtin:/vehicles/y25.toml"));
        let e = resolve(Kind::Vehicle, "y26", base).unwrap_err().to_string();
        assert!(
            e.contains("\"y26\"") && e.contains("wheelset, y25, y25-tare"),
            "{e}"
        );
        assert_eq!(
            resolve(Kind::Vehicle, "nothing/here.toml", base).unwrap(),
            base.join("nothing/here.toml")
        );
        // A file wins over the built-in of the same name.
        std::fs::write(base.join("y25"), "x").unwrap();
        assert_eq!(
            resolve(Kind::Vehicle, "y25", base).unwrap(),
            base.join("y25")
        );
    }
}
