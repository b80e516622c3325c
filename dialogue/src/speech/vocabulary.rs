//! The words a spoken instruction may use: objects, verbs, places, stored task names.
//!
//! Free speech with the recognizer's generic English model is poor, so what can be heard is
//! limited to these words, put together as the instruction grammar puts them
//! ([`super::SpokenGrammar`]). The defaults are the objects and verbs of the dissertation's
//! scenarios; the task library adds its task names, the objects its tasks use and the verbs
//! the user taught.

use crate::known::KnownTasks;
use std::collections::BTreeSet;

/// Objects of the dissertation's scenarios (chapters 4, 5 and 7), as leaves name them.
const DEFAULT_OBJECTS: &[&str] = &[
    "cup",
    "red_cup",
    "blue_cup",
    "green_cup",
    "sugar",
    "teapot",
    "milk",
    "bread",
    "sandwich",
    "orange",
    "apple",
    "burger",
    "spoon",
    "tray",
    "table",
    "shelf",
    "sink",
    "box",
    "lid",
    "pink_bar",
    "yellow_bar",
    "green_leg",
    "blue_leg",
    "red_leg",
    "white_leg",
    "black_leg",
];

/// Verbs of manipulation, each as spoken (a particle after a space: `pick up`). Words the
/// recognizer confuses with these are left out (`close` took `hold` and `push`; `onto`
/// took `under`; `plate` took `tray`): the round trip's figures in the README.
const DEFAULT_VERBS: &[&str] = &[
    "place", "put", "pick up", "take", "move", "bring", "hold", "give", "stack", "lift", "push",
    "pour",
];

/// Places, each as spoken.
const DEFAULT_PREPOSITIONS: &[&str] = &[
    "on",
    "in",
    "under",
    "behind",
    "beside",
    "near",
    "next to",
    "in front of",
    "on top of",
    "to the left of",
    "to the right of",
];

/// Words a recipe's name may be made of, one or two of them ("tea time", "breakfast"); a
/// recipe may also be called after one whole object ("sandwich").
const DEFAULT_NAME_WORDS: &[&str] = &[
    "tea",
    "time",
    "breakfast",
    "lunch",
    "dinner",
    "snack",
    "coffee",
    "table",
    "chair",
    "set",
    "up",
    "clear",
    "serve",
    "tidy",
    "morning",
    "evening",
];

/// What may be said: each entry as its spoken words, lower case, separated by single spaces.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Vocabulary {
    /// Objects, spoken without a determiner (`pink bar`).
    pub objects: BTreeSet<String>,
    /// Verbs, a particle after a space (`pick up`).
    pub verbs: BTreeSet<String>,
    /// Places (`in front of`).
    pub prepositions: BTreeSet<String>,
    /// Stored task names (`tea time`).
    pub tasks: BTreeSet<String>,
    /// Words a new recipe's name may be made of, one or two of them (`tea`, `time`).
    pub name_words: BTreeSet<String>,
}

impl Default for Vocabulary {
    /// The scenarios' objects, common manipulation verbs and places, no stored task.
    fn default() -> Vocabulary {
        let set = |words: &[&str]| words.iter().map(|w| w.to_string()).collect();
        Vocabulary {
            objects: DEFAULT_OBJECTS.iter().map(|o| spoken_name(o)).collect(),
            verbs: set(DEFAULT_VERBS),
            prepositions: set(DEFAULT_PREPOSITIONS),
            tasks: BTreeSet::new(),
            name_words: set(DEFAULT_NAME_WORDS),
        }
    }
}

/// A leaf's or task's name as spoken: `pink_bar` → `pink bar`.
pub fn spoken_name(name: &str) -> String {
    name.split('_')
        .filter(|w| !w.is_empty())
        .collect::<Vec<_>>()
        .join(" ")
}

impl Vocabulary {
    /// The defaults plus what `known` holds: its task names, the objects of its tasks and the
    /// verbs the user taught (`taught_verbs`).
    pub fn with_known<'a>(
        known: &dyn KnownTasks,
        taught_verbs: impl IntoIterator<Item = &'a str>,
    ) -> Vocabulary {
        let mut v = Vocabulary::default();
        for name in known.names() {
            if let Some(tree) = known.task(&name) {
                v.objects.extend(
                    tree.objects()
                        .iter()
                        .filter(|o| o.as_str() != grove_framework::task::ROBOT_TARGET)
                        .map(|o| spoken_name(o)),
                );
            }
            v.tasks.insert(spoken_name(&name));
        }
        v.verbs.extend(taught_verbs.into_iter().map(spoken_name));
        v
    }

    /// Adds objects by their leaf names (`pink_bar`).
    pub fn add_objects<'a>(&mut self, names: impl IntoIterator<Item = &'a str>) {
        self.objects.extend(names.into_iter().map(spoken_name));
    }

    /// Keeps only the entries whose every word `known_word` accepts (the recognizer's
    /// pronouncing dictionary); returns the words left out, sorted, so they can be reported.
    pub fn retain_pronounceable(&mut self, known_word: impl Fn(&str) -> bool) -> Vec<String> {
        let mut dropped = BTreeSet::new();
        let mut keep = |set: &mut BTreeSet<String>| {
            set.retain(|entry| {
                let missing: Vec<&str> = entry.split(' ').filter(|w| !known_word(w)).collect();
                dropped.extend(missing.iter().map(|w| w.to_string()));
                missing.is_empty()
            })
        };
        keep(&mut self.objects);
        keep(&mut self.verbs);
        keep(&mut self.prepositions);
        keep(&mut self.tasks);
        keep(&mut self.name_words);
        dropped.into_iter().collect()
    }

    /// Every word any entry uses, sorted.
    pub fn words(&self) -> BTreeSet<String> {
        [
            &self.objects,
            &self.verbs,
            &self.prepositions,
            &self.tasks,
            &self.name_words,
        ]
        .iter()
        .flat_map(|set| set.iter())
        .flat_map(|entry| entry.split(' '))
        .map(str::to_string)
        .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    #[test]
    fn names_are_spoken_as_words() {
        assert_eq!(spoken_name("pink_bar"), "pink bar");
        assert_eq!(spoken_name("tea_time"), "tea time");
        assert_eq!(spoken_name("cup"), "cup");
    }

    #[test]
    fn the_library_adds_its_tasks_objects_and_verbs() {
        let mut known = BTreeMap::new();
        known.insert(
            "tea_time".to_string(),
            crate::parse("place the kettle then the mug").unwrap(),
        );
        let v = Vocabulary::with_known(&known, ["wiggle"]);
        assert!(v.tasks.contains("tea time"));
        assert!(v.objects.contains("kettle") && v.objects.contains("mug"));
        assert!(v.verbs.contains("wiggle"));
        assert!(v.objects.contains("pink bar"), "the defaults stay");
    }

    #[test]
    fn unpronounceable_entries_are_dropped_and_named() {
        let mut v = Vocabulary::default();
        v.add_objects(["zorp_cup"]);
        let dropped = v.retain_pronounceable(|w| w != "zorp");
        assert_eq!(dropped, ["zorp"]);
        assert!(!v.objects.contains("zorp cup"));
        assert!(v.objects.contains("cup"));
    }
}
