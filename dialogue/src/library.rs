//! The task library: stored tasks, one file each in a folder.
//!
//! A task called `tea_time` is the file `tea_time.yaml` in the folder, a
//! [`TaskFile`] with its name and its tree in notation:
//!
//! ```yaml
//! name: "tea_time"
//! tree: "(AND (THEN (PLACE left_bread) …) (THEN (PLACE cup) …))"
//! ```
//!
//! Files are written with [`write_atomically`], so a crash mid-write leaves the old task or
//! the new one, never half of one. Opening the library reads every `.yaml`, `.yml` and `.json`
//! file; one that cannot be read is reported by name ([`LoadProblem`]) and the others still
//! load. Files whose names start with `.` (such as an interrupted write's temporary file) are
//! skipped.
//!
//! Verbs the user taught (beyond the verb lexicon) are kept in the same folder, one a line in
//! [`VERBS_FILE`] (`verbs.txt`, not a task file), and the parser takes them as verbs.
//!
//! The folder is `--library DIR` on the command line, else `$GROVE_LIBRARY`, else
//! `./grove-tasks` ([`default_dir`]).

use crate::known::KnownTasks;
use crate::lexicon;
use grove_framework::task::{write_atomically, TaskFile, Tree};
use std::collections::{BTreeMap, BTreeSet};
use std::fmt;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// The file of the library folder that keeps the taught verbs, one a line.
pub const VERBS_FILE: &str = "verbs.txt";

/// The environment variable naming the library folder.
pub const LIBRARY_ENV: &str = "GROVE_LIBRARY";

/// The library folder when none is given: `$GROVE_LIBRARY` if set (and not empty), else
/// `grove-tasks` in the current directory.
pub fn default_dir() -> PathBuf {
    match std::env::var_os(LIBRARY_ENV) {
        Some(dir) if !dir.is_empty() => PathBuf::from(dir),
        _ => PathBuf::from("grove-tasks"),
    }
}

/// Something the library could not do.
#[derive(Debug, Error)]
pub enum LibraryError {
    /// The name cannot name a stored task.
    #[error("`{name}` cannot be a task name: {why}")]
    BadName {
        /// The name as given.
        name: String,
        /// Why not.
        why: &'static str,
    },
    /// The folder could not be read.
    #[error("cannot read the task library {dir}: {source}")]
    ReadDir {
        /// The folder.
        dir: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The folder could not be made.
    #[error("cannot create the task library {dir}: {source}")]
    CreateDir {
        /// The folder.
        dir: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A word that cannot be taught as a verb.
    #[error("`{word}` cannot be taught as a verb: {why}")]
    BadVerb {
        /// The word as given.
        word: String,
        /// Why not.
        why: &'static str,
    },
    /// A task file could not be written.
    #[error("cannot write {file}: {source}")]
    Write {
        /// The file.
        file: PathBuf,
        /// Why.
        source: std::io::Error,
    },
}

/// A file of the library that could not be loaded; the others load all the same.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LoadProblem {
    /// The file.
    pub file: PathBuf,
    /// What is wrong with it, in one line.
    pub problem: String,
}

impl fmt::Display for LoadProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.file.display(), self.problem)
    }
}

/// What [`Library::store`] did.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Stored {
    /// The task's name, normalised (`tea_time`).
    pub name: String,
    /// The file it is in.
    pub file: PathBuf,
    /// Whether a task of that name was there before (and is now replaced).
    pub replaced: bool,
}

/// The longest task name, in characters.
const MAX_NAME: usize = 64;

/// The stored form of a task name said or typed: lower-case words joined by `_`
/// (`"Tea time"`, `"tea-time"` → `tea_time`). Refuses what could not be a file name or could
/// not be said in an instruction: path separators, an empty name, characters other than
/// letters, digits, spaces, `-` and `_`, and the words `and`, `or`, `then`, `while` (which
/// would split the name in two when said).
pub fn check_name(name: &str) -> Result<String, LibraryError> {
    let bad = |why| LibraryError::BadName {
        name: name.to_string(),
        why,
    };
    if name.contains(['/', '\\']) {
        return Err(bad("a name cannot hold a path separator"));
    }
    let words: Vec<String> = name
        .split(|c: char| c.is_whitespace() || c == '_' || c == '-')
        .filter(|w| !w.is_empty())
        .map(str::to_lowercase)
        .collect();
    if words.is_empty() {
        return Err(bad("a name needs at least one word"));
    }
    if words.iter().any(|w| !w.chars().all(char::is_alphanumeric)) {
        return Err(bad(
            "a name holds only letters, digits, spaces, `-` and `_`",
        ));
    }
    if words.iter().any(|w| lexicon::conjunction(w).is_some()) {
        return Err(bad(
            "`and`, `or`, `then` and `while` would split the name when said",
        ));
    }
    let joined = words.join("_");
    if joined.chars().count() > MAX_NAME {
        return Err(bad("a name has at most 64 characters"));
    }
    Ok(joined)
}

/// The stored tasks of one folder.
#[derive(Debug, Clone)]
pub struct Library {
    dir: PathBuf,
    tasks: BTreeMap<String, Tree>,
    files: BTreeMap<String, PathBuf>,
    verbs: BTreeSet<String>,
}

impl Library {
    /// Opens the library in `dir`, loading every task file in it. A folder that does not exist
    /// is an empty library (it is made when the first task is stored). Files that cannot be
    /// loaded come back as problems, by name.
    pub fn open(dir: impl Into<PathBuf>) -> Result<(Library, Vec<LoadProblem>), LibraryError> {
        let dir = dir.into();
        let mut library = Library {
            dir: dir.clone(),
            tasks: BTreeMap::new(),
            files: BTreeMap::new(),
            verbs: BTreeSet::new(),
        };
        let mut problems = Vec::new();
        if !dir.exists() {
            return Ok((library, problems));
        }
        let verbs_file = dir.join(VERBS_FILE);
        if verbs_file.is_file() {
            match std::fs::read_to_string(&verbs_file) {
                Ok(text) => {
                    for (n, line) in text.lines().enumerate() {
                        let line = line.trim();
                        if line.is_empty() || line.starts_with('#') {
                            continue;
                        }
                        match check_verb(line) {
                            Ok(verb) => {
                                library.verbs.insert(verb);
                            }
                            Err(e) => problems.push(LoadProblem {
                                file: verbs_file.clone(),
                                problem: format!("line {}: {e}", n + 1),
                            }),
                        }
                    }
                }
                Err(e) => problems.push(LoadProblem {
                    file: verbs_file.clone(),
                    problem: e.to_string(),
                }),
            }
        }
        let read = |source| LibraryError::ReadDir {
            dir: dir.clone(),
            source,
        };
        let mut paths: Vec<PathBuf> = Vec::new();
        for entry in std::fs::read_dir(&dir).map_err(read)? {
            let path = entry.map_err(read)?.path();
            let Some(file_name) = path.file_name().map(|n| n.to_string_lossy().into_owned()) else {
                continue;
            };
            let is_task = [".yaml", ".yml", ".json"]
                .iter()
                .any(|ext| file_name.ends_with(ext));
            if file_name.starts_with('.') || !is_task || !path.is_file() {
                continue;
            }
            paths.push(path);
        }
        paths.sort();
        for path in paths {
            if let Err(problem) = library.load_one(&path) {
                problems.push(LoadProblem {
                    file: path,
                    problem,
                });
            }
        }
        Ok((library, problems))
    }

    fn load_one(&mut self, path: &Path) -> Result<(), String> {
        let (file, tree) = TaskFile::load(path).map_err(|e| {
            // The error names the file already; keep only what is wrong.
            let text = e.to_string();
            let prefix = format!("{}: ", path.display());
            let text = text.strip_prefix(&prefix).unwrap_or(&text).to_string();
            text.replace('\n', " ")
        })?;
        let said = match &file.name {
            Some(name) => name.clone(),
            None => path
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default(),
        };
        let name = check_name(&said).map_err(|e| e.to_string())?;
        if let Some(other) = self.files.get(&name) {
            return Err(format!(
                "a second task called `{name}` (the first is in {})",
                other.display()
            ));
        }
        self.tasks.insert(name.clone(), tree);
        self.files.insert(name, path.to_path_buf());
        Ok(())
    }

    /// The library's folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The task called `name` (normalised as by [`check_name`]), if it is stored.
    pub fn get(&self, name: &str) -> Option<&Tree> {
        match check_name(name) {
            Ok(key) => self.tasks.get(&key),
            Err(_) => None,
        }
    }

    /// The stored tasks by name, in name order.
    pub fn iter(&self) -> impl Iterator<Item = (&str, &Tree)> {
        self.tasks.iter().map(|(n, t)| (n.as_str(), t))
    }

    /// How many tasks are stored.
    pub fn len(&self) -> usize {
        self.tasks.len()
    }

    /// Whether no task is stored.
    pub fn is_empty(&self) -> bool {
        self.tasks.is_empty()
    }

    /// The file that holds (or would hold) the task called `name`.
    pub fn file_of(&self, name: &str) -> Result<PathBuf, LibraryError> {
        let name = check_name(name)?;
        Ok(self
            .files
            .get(&name)
            .cloned()
            .unwrap_or_else(|| self.dir.join(format!("{name}.yaml"))))
    }

    /// Stores `tree` as the task called `name`, replacing one of that name. The file is written
    /// atomically; the folder is made if need be.
    pub fn store(&mut self, name: &str, tree: &Tree) -> Result<Stored, LibraryError> {
        let name = check_name(name)?;
        let file = self.file_of(&name)?;
        std::fs::create_dir_all(&self.dir).map_err(|source| LibraryError::CreateDir {
            dir: self.dir.clone(),
            source,
        })?;
        let text = TaskFile::new(Some(name.clone()), tree).to_yaml();
        write_atomically(&file, text.as_bytes()).map_err(|source| LibraryError::Write {
            file: file.clone(),
            source,
        })?;
        let replaced = self.tasks.insert(name.clone(), tree.clone()).is_some();
        self.files.insert(name.clone(), file.clone());
        tracing::info!(task = %name, file = %file.display(), replaced, "stored task");
        Ok(Stored {
            name,
            file,
            replaced,
        })
    }
}

impl Library {
    /// The verbs taught so far (beyond the lexicon), sorted.
    pub fn taught_verbs(&self) -> impl Iterator<Item = &str> {
        self.verbs.iter().map(String::as_str)
    }

    /// Teaches `word` as a verb and keeps it in the folder's [`VERBS_FILE`] (written
    /// atomically). Returns whether it is new (a verb of the lexicon is not new).
    pub fn teach_verb(&mut self, word: &str) -> Result<bool, LibraryError> {
        let verb = check_verb(word)?;
        if self.verbs.contains(&verb) || crate::verbs::is_lexicon_verb(&verb) {
            return Ok(false);
        }
        let mut all = self.verbs.clone();
        all.insert(verb.clone());
        std::fs::create_dir_all(&self.dir).map_err(|source| LibraryError::CreateDir {
            dir: self.dir.clone(),
            source,
        })?;
        let mut text = String::from("# Verbs taught to grove, one a line.\n");
        for v in &all {
            text.push_str(v);
            text.push('\n');
        }
        let file = self.dir.join(VERBS_FILE);
        write_atomically(&file, text.as_bytes())
            .map_err(|source| LibraryError::Write { file, source })?;
        self.verbs = all;
        tracing::info!(%verb, "taught verb");
        Ok(true)
    }
}

/// The stored form of a verb to teach: one lower-case word of letters (and `-`), no word of
/// the grammar's own (`the`, `and`, `on`, `quickly` …).
pub fn check_verb(word: &str) -> Result<String, LibraryError> {
    let verb = word.trim().to_lowercase();
    let bad = |why| LibraryError::BadVerb {
        word: word.trim().to_string(),
        why,
    };
    if verb.is_empty() || verb.len() > MAX_NAME {
        return Err(bad("a verb is one word of 1 to 64 letters"));
    }
    if !verb.chars().all(|c| c.is_alphabetic() || c == '-') {
        return Err(bad("a verb is one word of letters"));
    }
    if lexicon::is_function_word(&verb) || lexicon::is_common_adjective(&verb) {
        return Err(bad("it is a word of the grammar's own"));
    }
    Ok(verb)
}

impl KnownTasks for Library {
    fn task(&self, name: &str) -> Option<&Tree> {
        self.tasks.get(name)
    }
    fn knows_verb(&self, word: &str) -> bool {
        self.verbs.contains(word)
    }
    fn names(&self) -> Vec<String> {
        self.tasks.keys().cloned().collect()
    }
    fn is_empty(&self) -> bool {
        self.tasks.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names() {
        assert_eq!(check_name("Tea time").unwrap(), "tea_time");
        assert_eq!(check_name(" tea-time ").unwrap(), "tea_time");
        assert_eq!(check_name("EKET").unwrap(), "eket");
        for bad in [
            "",
            "  ",
            "../x",
            "a/b",
            "a\\b",
            "tea.time",
            "tea and cake",
            "x;y",
        ] {
            assert!(check_name(bad).is_err(), "{bad:?}");
        }
        let e = check_name("a/b").unwrap_err().to_string();
        assert!(e.contains("path separator"), "{e}");
    }
}
