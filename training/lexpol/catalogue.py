"""The task catalogue: MetaWorld task names, their descriptions and paraphrases.

One data file (``data/tasks.yaml``) is the home of every task's description and paraphrases;
``data/pair_texts.tsv`` (written by ``scripts/pair_texts.py`` from its templates) holds the
near-opposite pairs' template texts, which only the context node's classifier fits on. The
held-out phrasings used to evaluate routing live in ``data/heldout_paraphrases.yaml`` and
``data/heldout_mt50_*.tsv`` and are never read by training code; a held-out set that training
should learn from joins ``tasks.yaml`` by ``scripts/add_training_texts.py --heldout-set``, and
its file goes.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from functools import cache
from importlib import resources
from pathlib import Path

import yaml

__all__ = ["Task", "TaskCatalogue", "TaskTextsError", "UnknownTaskError", "fitted_texts",
           "known_texts", "load_catalogue", "load_heldout", "load_heldout_sets", "read_task_texts",
           "task_name_key", "text_key", "training_words"]


class TaskTextsError(ValueError):
    """A ``task<TAB>text`` file that cannot be read; the message names the line."""


class UnknownTaskError(KeyError):
    """A task or benchmark name that the catalogue does not know."""

    def __str__(self) -> str:  # KeyError quotes its message; keep it readable
        return str(self.args[0])


@dataclass(frozen=True)
class Task:
    """One MetaWorld task as the catalogue describes it."""

    name: str
    """MetaWorld v3 environment name, e.g. ``drawer-open-v3``."""
    description: str
    """Canonical natural-language description."""
    paraphrases: tuple[str, ...]
    """Training paraphrases of the description."""
    scripted_policy: str | None
    """Class name of the task's scripted controller in ``metaworld.policies`` (None: none)."""
    demo_text: str = ""
    """The instruction ``lexpol demo`` types for this task (the description unless set)."""

    @property
    def training_texts(self) -> tuple[str, ...]:
        """The canonical description followed by the training paraphrases."""
        return (self.description, *self.paraphrases)


@dataclass(frozen=True)
class TaskCatalogue:
    """All tasks, indexed by name, plus the benchmark task lists."""

    version: str
    tasks: dict[str, Task]
    benchmarks: dict[str, tuple[str, ...]]
    opposites: dict[str, str] = field(default_factory=dict)
    """Each task of a near-opposite pair (goals that undo each other: lock/unlock, open/close,
    push/pull, in/out), mapped to the other one; a text resolved or routed to the wrong one of a
    pair sends the arm the wrong way."""

    def task(self, name: str) -> Task:
        """Return the task called ``name`` or raise :class:`UnknownTaskError`."""
        try:
            return self.tasks[name]
        except KeyError:
            raise UnknownTaskError(
                f"unknown task {name!r}; known tasks: {', '.join(sorted(self.tasks))}"
            ) from None

    def benchmark(self, name: str) -> tuple[str, ...]:
        """Task names of ``name``: ``MT10``, ``MT50``, a task, or task names joined by commas."""
        if name in self.benchmarks:
            return self.benchmarks[name]
        names = tuple(n.strip() for n in name.split(","))
        unknown = [n for n in names if n not in self.tasks]
        if unknown:
            raise UnknownTaskError(
                f"unknown benchmark or task(s) {unknown}; use one of {sorted(self.benchmarks)}, "
                "a task name or comma-separated task names"
            )
        return names

    def pair_texts(self, tasks: tuple[str, ...]) -> list[tuple[str, str]]:
        """``(task, text)`` template texts of the near-opposite pairs whose two tasks are both
        in ``tasks`` (``data/pair_texts.tsv``): the pair's tasks share objects and differ in the
        verb phrase, "pull the drawer out" against "push the drawer in"."""
        inside = {t for t in tasks if self.opposites.get(t) in tasks}
        return [(t, x) for t, x in _pair_texts() if t in inside]

    def benchmark_of(self, tasks: tuple[str, ...]) -> str:
        """The name of the benchmark made of exactly ``tasks`` (in order), else the task names
        joined by commas (which :meth:`benchmark` reads back)."""
        for name, names in self.benchmarks.items():
            if tuple(names) == tuple(tasks):
                return name
        return ",".join(tasks)


@cache
def load_catalogue() -> TaskCatalogue:
    """Load and validate the packaged task catalogue (cached)."""
    raw = yaml.load(resources.files("lexpol.data").joinpath("tasks.yaml").read_text(),
                    Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))  # ~10k lines
    tasks = {
        name: Task(
            name=name,
            description=entry["description"].strip(),
            paraphrases=tuple(p.strip() for p in entry.get("paraphrases", [])),
            scripted_policy=entry.get("scripted_policy"),
            demo_text=entry.get("demo", entry["description"]).strip(),
        )
        for name, entry in raw["tasks"].items()
    }
    benchmarks = {b: tuple(names) for b, names in raw["benchmarks"].items()}
    for bench, names in benchmarks.items():
        missing = [n for n in names if n not in tasks]
        if missing:
            raise ValueError(f"benchmark {bench} lists tasks missing from the catalogue: {missing}")
    opposites: dict[str, str] = {}
    for pair in raw.get("near_opposites", []):
        unknown = [n for n in pair if n not in tasks]
        if len(pair) != 2 or unknown or set(pair) & set(opposites):
            raise ValueError(f"near_opposites: {pair} is not a pair of two catalogue tasks each "
                             "in one pair only")
        opposites[pair[0]], opposites[pair[1]] = pair[1], pair[0]
    return TaskCatalogue(version=str(raw["version"]), tasks=tasks, benchmarks=benchmarks,
                         opposites=opposites)


@cache
def _pair_texts() -> tuple[tuple[str, str], ...]:
    return tuple(read_task_texts(resources.files("lexpol.data").joinpath("pair_texts.tsv")))


@cache
def load_heldout() -> dict[str, tuple[str, ...]]:
    """Held-out phrasings per MT10 task, for routing evaluation only."""
    raw = yaml.safe_load(
        resources.files("lexpol.data").joinpath("heldout_paraphrases.yaml").read_text()
    )
    return {task: tuple(texts) for task, texts in raw["phrasings"].items()}


@cache
def load_heldout_sets() -> dict[str, tuple[tuple[str, str], ...]]:
    """Every held-out set by its name, as ``(task, text)`` pairs, for evaluation only: A is
    ``heldout_paraphrases.yaml``, the others (B to Z, then AA, AB, ... as spreadsheet columns)
    ``heldout_mt50_<name>.tsv``, in that order. B to AC are training texts since catalogue 1.8,
    AD to BU since 1.9; BV is the first set held out from 1.9."""
    sets = {"A": tuple((t, x) for t, texts in load_heldout().items() for x in texts)}
    data = resources.files("lexpol.data")
    names = [f.name.removeprefix("heldout_mt50_").removesuffix(".tsv")
             for f in data.iterdir() if f.name.startswith("heldout_mt50_")]
    for name in sorted(names, key=lambda n: (len(n), n)):
        sets[name.upper()] = tuple(read_task_texts(data.joinpath(f"heldout_mt50_{name}.tsv")))
    return sets


def task_texts(source: str | Path, tasks: tuple[str, ...] | None = None
               ) -> list[tuple[str, str]]:
    """``(task, text)`` pairs of the held-out set named ``source`` (A, BV, ... as
    :func:`load_heldout_sets` names them; its lines for ``tasks``, default all) or else of the
    ``task<TAB>text`` file ``source`` (:func:`read_task_texts`)."""
    sets = load_heldout_sets()
    name = str(source).upper()
    if name in sets and not Path(source).exists():
        pairs = [(t, x) for t, x in sets[name] if tasks is None or t in tasks]
        if not pairs:
            raise TaskTextsError(f"held-out set {name} has no line for these tasks")
        return pairs
    if not Path(source).is_file():
        raise TaskTextsError(f"{source}: no such file, nor a held-out set ({', '.join(sets)})")
    return read_task_texts(source, tasks)


def fitted_texts() -> tuple[str, ...]:
    """The texts the gates and the context node's classifiers are fit on: each task's training
    texts, then the pair texts."""
    cat = load_catalogue()
    return (*(x for task in cat.tasks.values() for x in task.training_texts),
            *(x for _, x in cat.pair_texts(tuple(cat.tasks))))


def known_texts(except_sets: tuple[str, ...] = ()) -> tuple[str, ...]:
    """Every text the packaged data holds: :func:`fitted_texts` and every held-out line (but
    those of the sets named in ``except_sets``), for checking that a new text repeats none of
    them (compare by :func:`text_key`)."""
    return (*fitted_texts(),
            *(x for name, lines in load_heldout_sets().items() if name not in except_sets
              for _, x in lines))


@cache
def training_words() -> frozenset[str]:
    """Every word of :func:`fitted_texts` (lower case, letters only: a hyphenated or an
    apostrophe's word counts as its parts), held-out lines not among them: the words the gates
    and classifiers were fit on, which :mod:`lexpol.spelling` never changes."""
    return frozenset(w for x in fitted_texts() for w in re.findall(r"[a-z]+", x.lower()))


def task_name_key(text: str) -> str:
    """``text`` as a task's name is compared: lower case, without its version ("-v3"), words
    joined by single spaces ("Plate-Slide-Back-Side-v3" and "plate slide back side" alike)."""
    words = re.findall(r"[a-z0-9]+", text.lower())
    return " ".join(words[:-1] if words and re.fullmatch(r"v\d+", words[-1]) else words)


def text_key(text: str) -> str:
    """``text`` as training texts and held-out lines are compared for repeats: lower case,
    letters, digits and spaces only."""
    return re.sub(r"[^a-z0-9 ]", "", text.lower()).strip()


def read_task_texts(path: str | Path, tasks: tuple[str, ...] | None = None
                    ) -> list[tuple[str, str]]:
    """``(task, text)`` pairs from a file of ``task<TAB>text`` lines (``#`` comments and blank
    lines skipped), refusing with the line number a line without a tab, an empty text, or a task
    outside ``tasks`` (default: the catalogue's)."""
    known = tasks or tuple(load_catalogue().tasks)
    pairs = []
    for n, line in enumerate(Path(path).read_text().splitlines(), 1):
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        task, sep, text = line.partition("\t")
        task, text = task.strip(), text.strip()
        if not sep:
            raise TaskTextsError(f"{path}:{n}: expected 'task<TAB>text', found no tab: {line!r}")
        if not text:
            raise TaskTextsError(f"{path}:{n}: the text for {task!r} is empty")
        if task not in known:
            raise TaskTextsError(f"{path}:{n}: task {task!r} is not one of this policy's tasks "
                                 f"({', '.join(known[:5])}{', ...' if len(known) > 5 else ''})")
        pairs.append((task, text))
    if not pairs:
        raise TaskTextsError(f"{path}: no 'task<TAB>text' lines")
    return pairs
