"""ROS-free logic behind the context node: resolving a task text to a known task.

The ROS nodes in ``ros_ws/src/lexpol_nodes`` only wire topics, parameters and timers to these;
the simulator's episodes are in :mod:`lexpol.episodes`.
"""

from __future__ import annotations

import hashlib
import threading
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch

from lexpol.bundle import read_manifest
from lexpol.catalogue import load_catalogue, task_name_key
from lexpol.encoder import (
    DEFAULT_ENCODER,
    JOINT_SEPARATOR,
    SPLIT_MODELS,
    JointEncoder,
    TextEncoder,
    cache_root,
    check_task_text,
    save_to_cache,
    split_encoder_id,
)
from lexpol.models import fit_softmax_regression

__all__ = ["CLASSIFIER_ENCODERS", "DEFAULT_TASKS", "RESOLUTIONS", "ContextResolver",
           "ResolvedContext", "TaskClassifier", "LatestOnlyWorker", "classifier_encoders",
           "context_settings", "warm_caches"]


@dataclass(frozen=True)
class ResolvedContext:
    """An accepted task description."""

    text: str
    embedding: np.ndarray
    task: str
    """The known task the text resolves to."""
    similarity: float
    """Cosine similarity to the nearest catalogue text of that task."""
    confidence: float = 1.0
    """The resolver's probability of that task (1.0 for nearest-text resolution)."""
    read_as: str = ""
    """The text as the encoder read it (its goal phrasing with a ``+goal`` encoder)."""


RESOLUTIONS = ("classifier", "nearest")
DEFAULT_TASKS = "MT10"
"""The tasks a text resolves to when a bundle names none (the context node's default)."""
CLASSIFIER_ENCODERS = {"MT50": ("all-mpnet-base-v2+goal+words",)}
"""The second opinions of the task classifier, by benchmark (docs/results/mt50-scripted-gate.md:
how they were chosen, and what they gain on sets written after)."""
# A pair text's weight in the resolver's fit, against 1 for a catalogue training text: chosen on
# held-out sets A-K (0.25, 0.5 and 1 tried; 0.25 fewest misses), tested on L and M.
PAIR_TEXT_WEIGHT = 0.25
# Part of a cached classifier's key: change it when fit_softmax_regression changes its answer.
FIT_VERSION = "softmax-regression-lbfgs-300"


class ContextResolver:
    """Encodes task descriptions and resolves each to a known task.

    ``classifier`` (default): a linear softmax classifier over the tasks on the standardised
    frozen embedding, fitted at construction on the catalogue's training texts, so every other
    task's texts, the near-opposites and near-twins among them, are its negatives. ``nearest``:
    the task of the most similar training text. Frozen MiniLM puts opposites close (cosine 0.97
    for window-open/-close), and the nearest text often is the opposite's; on MT50's held-out
    phrasings the classifier resolves more to their own task (``scripts/resolve_heldout.py``
    prints both). The classifier also fits on the catalogue's near-opposite pair texts
    (:meth:`~lexpol.catalogue.TaskCatalogue.pair_texts`: minimal pairs that differ only in the
    direction they ask for), each at ``pair_weight`` of a training text. A text that is a task's
    name ("drawer-open-v3", "plate slide back side") resolves to that task, with confidence 1.
    More frozen encoders can give second opinions (``classifier_encoders``): the classifier reads
    the :class:`~lexpol.encoder.JointEncoder` of ``encoder`` and them, so each has a classifier of
    its own, fitted alike on its features of the same texts, whose logits are added to the
    first's at :data:`~lexpol.encoder.SECOND_OPINION_WEIGHT`; the context, the nearest text and
    its similarity stay ``encoder``'s. A joint ``encoder`` gives its later parts' opinions alike,
    and serves their context too.

    :param encoder: the frozen text encoder (the served context's).
    :param tasks: benchmark or task names the texts may resolve to (``MT10``, ``MT50``, ...).
    :param resolution: ``classifier`` or ``nearest``.
    :param pair_weight: weight of a pair text in the classifier's fit (0: left out).
    :param classifier_encoders: further frozen encoders, each a second opinion.
    """

    def __init__(self, encoder: TextEncoder, tasks: str = "MT10",
                 resolution: str = "classifier", pair_weight: float = PAIR_TEXT_WEIGHT,
                 classifier_encoders: Sequence[TextEncoder] = ()) -> None:
        if resolution not in RESOLUTIONS:
            raise ValueError(f"resolution must be one of {RESOLUTIONS}, not {resolution!r}")
        catalogue = load_catalogue()
        self.encoder = encoder
        self.classifier_encoders = tuple(classifier_encoders)
        self.tasks = catalogue.benchmark(tasks)
        self.resolution = resolution
        self.classified = (JointEncoder.of([encoder, *self.classifier_encoders])
                           if self.classifier_encoders else encoder)
        """The encoder the classifier reads: ``encoder`` and the second opinions'."""
        texts, owners = [], []
        for i, name in enumerate(self.tasks):
            for text in catalogue.task(name).training_texts:
                texts.append(text)
                owners.append(i)
        self._index = encoder.encode(texts)
        self._owners = np.array(owners)
        self._names = {task_name_key(name): i for i, name in enumerate(self.tasks)}
        if resolution == "classifier":
            pairs = catalogue.pair_texts(self.tasks) if pair_weight else []
            pair_texts = [text for _, text in pairs]
            y = np.concatenate([self._owners, [self.tasks.index(task) for task, _ in pairs]])
            weights = (np.concatenate([np.ones(len(texts)), np.full(len(pairs), pair_weight)])
                       if pairs else None)

            x = self._classified_features(self._index, texts)
            if pairs:
                x = np.vstack([x, self.classified.encode(pair_texts)])
            self.classifier = TaskClassifier(x, y, len(self.tasks), sample_weights=weights,
                                             blocks=self.classified.blocks)

    def _classified_features(self, emb: np.ndarray, texts: str | list[str]) -> np.ndarray:
        """What the classifier reads of ``texts``, from ``encoder``'s embedding ``emb`` of them
        and the second opinions' (``encoder`` is not run again)."""
        if self.classified is self.encoder:
            return emb
        # a joint encoder's context is its parts' over sqrt(their number): undo that for its
        # pieces before the joint classified encoder divides by its own
        served = emb * np.sqrt(len(self.encoder.parts))
        return self.classified.join([served, *(e.encode(texts) for e in self.classifier_encoders)])

    def _probabilities(self, emb: np.ndarray, text: str) -> np.ndarray:
        return self.classifier.probabilities(self._classified_features(emb, text))

    def resolve(self, text: str | bytes) -> ResolvedContext:
        """Encode ``text``; raises :class:`~lexpol.encoder.InvalidTaskTextError` on bad text."""
        clean = check_task_text(text)
        emb = self.encoder.encode(clean)
        sims = self._index @ emb
        if (named := self._names.get(task_name_key(clean))) is not None:
            task, confidence = named, 1.0
        elif self.resolution == "classifier":
            probs = self._probabilities(emb, clean)
            task = int(probs.argmax())
            confidence = float(probs[task])
        else:
            task, confidence = int(self._owners[sims.argmax()]), 1.0
        similarity = float(sims[self._owners == task].max())
        return ResolvedContext(clean, emb, self.tasks[task], similarity, confidence,
                               self.encoder.read_as(clean))


class LatestOnlyWorker:
    """Runs ``handle(item, skipped)`` on a thread of its own for the latest item submitted.

    An item submitted while another is being handled waits; one submitted while an item is still
    waiting replaces it, so a burst costs at most one handling after the current one and the last
    item is always handled. ``skipped`` is the list of the items replaced since the last handling,
    oldest first, for ``handle`` to report. An exception from ``handle`` goes to ``on_error`` and
    the worker goes on with the next item.

    :param handle: called with each item it reaches and the items it skipped for it.
    :param on_error: called with an exception ``handle`` raised.
    :param name: the thread's name.
    """

    def __init__(self, handle: Callable[[object, list], None],
                 on_error: Callable[[BaseException], None], name: str = "latest-only") -> None:
        self._handle, self._on_error = handle, on_error
        self._cond = threading.Condition()
        self._waiting: list = []  # the latest item last, those it replaced before it
        self._busy = self._closed = False
        self._thread = threading.Thread(target=self._run, name=name, daemon=True)
        self._thread.start()

    def submit(self, item: object) -> None:
        with self._cond:
            if self._closed:
                raise RuntimeError("submit to a closed LatestOnlyWorker")
            self._waiting.append(item)
            self._cond.notify_all()

    def wait_idle(self, timeout: float | None = None) -> bool:
        """Block until nothing is waiting or being handled; False on timeout."""
        with self._cond:
            return self._cond.wait_for(lambda: not self._waiting and not self._busy, timeout)

    def close(self, timeout: float | None = None) -> None:
        """Stop after the item being handled (those waiting are dropped) and join the thread."""
        with self._cond:
            self._closed = True
            self._waiting.clear()
            self._cond.notify_all()
        self._thread.join(timeout)

    def _run(self) -> None:
        while True:
            with self._cond:
                self._cond.wait_for(lambda: self._waiting or self._closed)
                if self._closed:
                    return
                *skipped, item = self._waiting
                self._waiting = []
                self._busy = True
            try:
                self._handle(item, skipped)
            except Exception as e:  # reported; the worker goes on with the next item
                self._on_error(e)
            finally:
                with self._cond:
                    self._busy = False
                    self._cond.notify_all()


class TaskClassifier:
    """Multinomial logistic regression on standardised embeddings (L-BFGS, L2 penalty).

    The fit is convex, so its answer is a function of the data: it is kept in
    ``cache_root()/classifiers``, keyed by a hash of everything it depends on, and a context
    node that starts on the same texts reads it back instead of fitting again (seconds for
    MT50's ~10k texts).

    :param x: training embeddings ``(N, dim)``.
    :param y: their task indices ``(N,)``.
    :param n_tasks: number of tasks.
    :param l2: weight of the squared-weight penalty.
    :param sample_weights: each row's weight in the fit ``(N,)``; ``None``: all 1.
    :param blocks: ``(size, weight)`` of column blocks fit apart, their logits added at the
        weights (a joint encoder's :attr:`~lexpol.encoder.TextEncoder.blocks`); ``None``: one.
    :param cache: keep and reuse fits on disk.
    """

    def __init__(self, x: np.ndarray, y: np.ndarray, n_tasks: int, l2: float = 1e-3,
                 sample_weights: np.ndarray | None = None,
                 blocks: Sequence[tuple[int, float]] | None = None, cache: bool = True) -> None:
        self.mean, self.std = x.mean(0), x.std(0) + 1e-6
        feats = np.ascontiguousarray((x - self.mean) / self.std, dtype=np.float32)
        labels = np.ascontiguousarray(y, dtype=np.int64)
        weights = None if sample_weights is None else np.ascontiguousarray(sample_weights,
                                                                           dtype=np.float32)
        blocks = tuple(blocks) if blocks is not None and len(blocks) > 1 else None
        path = _fit_path(feats, labels, n_tasks, l2, weights, blocks) if cache else None
        if path is not None and path.is_file():
            with np.load(path) as fit:
                self.w, self.b = fit["w"], fit["b"]
            return
        w, b = fit_softmax_regression(torch.from_numpy(feats), torch.from_numpy(labels), n_tasks,
                                      l2, None if weights is None else torch.from_numpy(weights),
                                      blocks)
        self.w, self.b = w.numpy(), b.numpy()
        if path is not None:
            save_to_cache(path, lambda f: np.savez(f, w=self.w, b=self.b))

    def logits(self, emb: np.ndarray) -> np.ndarray:
        """Each task's logit for one embedding ``(dim,)``, or each row's for ``(n, dim)``."""
        return ((emb - self.mean) / self.std) @ self.w + self.b

    def probabilities(self, emb: np.ndarray) -> np.ndarray:
        """Probability of each task for one embedding ``(dim,)``."""
        return _softmax(self.logits(emb))


def _softmax(logits: np.ndarray) -> np.ndarray:
    e = np.exp(logits - logits.max())
    return e / e.sum()


def _fit_path(feats: np.ndarray, labels: np.ndarray, n_tasks: int, l2: float,
              weights: np.ndarray | None, blocks: tuple | None) -> Path:
    key = f"{FIT_VERSION}|{feats.shape}|{n_tasks}|{l2!r}" + (f"|{blocks}" if blocks else "")
    digest = hashlib.sha256(key.encode())
    for array in (feats, labels, weights):
        digest.update(b"-" if array is None else array.tobytes())
    return cache_root() / "classifiers" / f"{digest.hexdigest()}.npz"


def context_settings(bundle: str | Path) -> tuple[str, str]:
    """``(encoder, tasks)``: the encoder and the benchmark a context node serving ``bundle``
    resolves texts with. The encoder is the bundle's when it is made of models known by id (the
    default and those of :data:`~lexpol.encoder.SPLIT_MODELS`, with or without feature suffixes,
    alone or joined); a local model folder's id is not its path, so the default model stands in.
    The tasks are the benchmark made of the bundle's tasks (TMAZE for the T-maze's). Raises
    :class:`~lexpol.bundle.BundleError` when the manifest is unreadable."""
    manifest = read_manifest(bundle)
    tasks = tuple(manifest.get("tasks", ()))
    if any(t.startswith("tmaze-") for t in tasks):
        benchmark = "TMAZE"
    else:
        benchmark = load_catalogue().benchmark_of(tasks) if tasks else DEFAULT_TASKS
    encoder = manifest.get("encoder", {}).get("id") or DEFAULT_ENCODER
    known = (DEFAULT_ENCODER, *SPLIT_MODELS)
    if any(split_encoder_id(part)[0] not in known for part in encoder.split(JOINT_SEPARATOR)):
        encoder = DEFAULT_ENCODER
    return encoder, benchmark


def classifier_encoders(tasks: str, setting: str = "auto", encoder: str = "") -> tuple[str, ...]:
    """The encoders whose own classifiers give the task classifier second opinions:
    ``setting`` ``"auto"`` gives those of :data:`CLASSIFIER_ENCODERS` for ``tasks`` (none for
    other task lists) less the parts of ``encoder`` (a joint encoder already gives them), else it
    names them, comma-separated ("" for none)."""
    if setting.strip() == "auto":
        served = set(encoder.split(JOINT_SEPARATOR))
        return tuple(e for e in CLASSIFIER_ENCODERS.get(tasks, ()) if e not in served)
    return tuple(e.strip() for e in setting.split(",") if e.strip())


def warm_caches(bundles: Iterable[str | Path],
                progress: Callable[[str], None] = print) -> list[tuple[str, str]]:
    """Embed the catalogue's texts and fit the task classifier for each ``(encoder, tasks)`` the
    ``bundles`` are served with, into the on-disk caches, so that a context node serving any of
    them starts in seconds (MT50's ~10,000 texts take about a minute to embed on two cores).
    Returns the settings warmed, each once."""
    done: list[tuple[str, str]] = []
    encoders: dict[str, TextEncoder] = {}
    for bundle in bundles:
        settings = context_settings(bundle)
        if settings in done:
            continue
        encoder_id, tasks = settings
        start = time.monotonic()
        beside = classifier_encoders(tasks, encoder=encoder_id)
        for needed in (encoder_id, *beside):
            if needed not in encoders:  # one model load per encoder, not per setting
                encoders[needed] = TextEncoder(needed)
        resolver = ContextResolver(encoders[encoder_id], tasks,
                                   classifier_encoders=[encoders[e] for e in beside])
        also = "".join(f" + {e} (second opinion)" for e in beside)
        progress(f"{encoder_id}{also} x {tasks}: {len(resolver._index)} texts, "
                 f"{time.monotonic() - start:.1f} s ({Path(bundle).name})")
        done.append(settings)
    return done
