"""Writes ``lexpol/data/pair_texts.tsv``: template texts for the catalogue's near-opposite pairs
(``python scripts/pair_texts.py``). Each pair shares its objects and each task has its own verb
phrases (``{o}`` is the object), so the two tasks' texts differ only in the direction they ask
for: minimal pairs that teach the context node's classifier which words carry the goal
(``lexpol.serving.ContextResolver`` fits on them at ``PAIR_TEXT_WEIGHT``). Every expansion that
repeats a held-out line (every set, up to case and punctuation) or has sentence cosine >= 0.95
to one (all-MiniLM-L6-v2) is left out; run it with the ROS env sourced."""

from __future__ import annotations

from importlib import resources

from lexpol.catalogue import load_catalogue, load_heldout_sets, text_key
from lexpol.encoder import TextEncoder

HEADER = """# Near-opposite pair texts: written by scripts/pair_texts.py from its templates (each
# pair's two tasks share objects and differ in the verb phrase), less every expansion that
# repeats a line of a held-out set (A, BV on) or has sentence cosine >= 0.95 to one. Training texts
# of the context node's classifier only (lexpol.serving.ContextResolver, PAIR_TEXT_WEIGHT).
"""

PAIRS = {
    ("door-open-v3", "door-close-v3"): (
        ["the door", "the cabinet door", "the hinged door", "the door of the safe"],
        {"door-open-v3": ["open {o}", "pull {o} open", "swing {o} open", "get {o} open",
                          "pull on {o} until it is open", "swing {o} out on its hinge",
                          "draw {o} open", "make {o} open", "leave {o} open"],
         "door-close-v3": ["close {o}", "shut {o}", "push {o} shut", "swing {o} shut",
                           "push {o} closed", "push on {o} until it is closed",
                           "swing {o} closed on its hinge", "get {o} shut", "leave {o} shut"]}),
    ("door-lock-v3", "door-unlock-v3"): (
        ["the door", "the door's lock", "the lock on the door", "the door latch",
         "the lock lever on the door"],
        {"door-lock-v3": ["lock {o}", "turn {o} to locked", "set {o} to locked", "bolt {o}",
                          "twist {o} clockwise", "rotate {o} clockwise", "latch {o}",
                          "leave {o} locked", "make {o} locked", "push {o} down",
                          "turn {o} downward", "rotate {o} down", "press {o} downward"],
         "door-unlock-v3": ["unlock {o}", "turn {o} to unlocked", "set {o} to unlocked",
                            "unbolt {o}", "twist {o} counter-clockwise",
                            "rotate {o} counter-clockwise", "unlatch {o}", "leave {o} unlocked",
                            "make {o} unlocked", "push {o} up", "turn {o} upward",
                            "rotate {o} up", "lift {o} upward"]}),
    ("drawer-open-v3", "drawer-close-v3"): (
        ["the drawer", "the desk drawer", "the drawer of the dresser", "the little drawer"],
        {"drawer-open-v3": ["open {o}", "pull {o} open", "pull {o} out", "slide {o} out",
                            "draw {o} out", "pull out {o}", "get {o} open", "yank {o} out",
                            "leave {o} open"],
         "drawer-close-v3": ["close {o}", "shut {o}", "push {o} in", "slide {o} in",
                             "push {o} shut", "push in {o}", "get {o} shut", "shove {o} in",
                             "leave {o} shut"]}),
    ("window-open-v3", "window-close-v3"): (
        ["the window", "the sliding window", "the window pane", "the glass window"],
        {"window-open-v3": ["open {o}", "slide {o} open", "push {o} open", "get {o} open",
                            "move {o} to open", "slide open {o}", "leave {o} open"],
         "window-close-v3": ["close {o}", "slide {o} shut", "push {o} shut", "get {o} shut",
                             "move {o} to closed", "slide shut {o}", "leave {o} shut"]}),
    ("faucet-open-v3", "faucet-close-v3"): (
        ["the faucet", "the tap", "the water tap", "the faucet handle"],
        {"faucet-open-v3": ["turn on {o}", "turn {o} on", "open {o}", "switch on {o}",
                            "twist {o} counter-clockwise", "rotate {o} counter-clockwise",
                            "get {o} running", "start {o}", "leave {o} on"],
         "faucet-close-v3": ["turn off {o}", "turn {o} off", "close {o}", "switch off {o}",
                             "twist {o} clockwise", "rotate {o} clockwise", "stop {o}",
                             "shut off {o}", "leave {o} off"]}),
    ("assembly-v3", "disassemble-v3"): (
        ["the nut", "the ring", "the washer", "the round nut"],
        {"assembly-v3": ["put {o} onto the peg", "place {o} on the peg", "fit {o} over the peg",
                         "slide {o} down onto the peg", "drop {o} onto the peg",
                         "mount {o} on the peg", "thread {o} onto the peg"],
         "disassemble-v3": ["take {o} off the peg", "lift {o} off the peg",
                            "pull {o} up off the peg", "slide {o} up and off the peg",
                            "remove {o} from the peg", "unmount {o} from the peg",
                            "get {o} off the peg"]}),
    ("peg-insert-side-v3", "peg-unplug-side-v3"): (
        ["the peg", "the plug", "the side peg", "the pin"],
        {"peg-insert-side-v3": ["insert {o} into the hole", "plug {o} in", "push {o} into the hole",
                                "put {o} into the hole sideways", "slide {o} into the box",
                                "plug {o} into the box", "stick {o} in the hole"],
         "peg-unplug-side-v3": ["remove {o} from the hole", "unplug {o}",
                                "pull {o} out of the hole",
                                "take {o} out of the hole sideways", "slide {o} out of the box",
                                "unplug {o} from the box", "yank {o} out of the hole"]}),
    ("coffee-push-v3", "coffee-pull-v3"): (
        ["the mug", "the cup", "the coffee mug", "the coffee cup"],
        {"coffee-push-v3": ["push {o} under the coffee machine", "slide {o} under the spout",
                            "move {o} forward under the machine", "shove {o} in under the machine",
                            "put {o} beneath the coffee machine", "push {o} away from you",
                            "push {o} in to the machine"],
         "coffee-pull-v3": ["pull {o} out from the coffee machine", "slide {o} out from the spout",
                            "move {o} back from the machine", "drag {o} out from the machine",
                            "take {o} away from the coffee machine", "pull {o} toward you",
                            "pull {o} back to you"]}),
    ("stick-push-v3", "stick-pull-v3"): (
        ["the container", "the box", "the thermos", "the canister"],
        {"stick-push-v3": ["push {o} with the stick", "use the stick to push {o}",
                           "shove {o} away with the stick", "push {o} forward using the stick",
                           "take the stick and push {o} away", "nudge {o} away with the stick"],
         "stick-pull-v3": ["pull {o} with the stick", "use the stick to pull {o}",
                           "drag {o} closer with the stick", "pull {o} back using the stick",
                           "take the stick and pull {o} in",
                           "hook {o} toward you with the stick"]}),
    ("handle-press-v3", "handle-pull-v3"): (
        ["the handle", "the lever handle", "the red handle", "the grip"],
        {"handle-press-v3": ["press {o} down", "push {o} down", "lower {o}", "push down {o}",
                             "press down on {o}", "move {o} down", "bring {o} down"],
         "handle-pull-v3": ["pull {o} up", "lift {o} up", "raise {o}", "pull up {o}",
                            "pull up on {o}", "move {o} up", "bring {o} up"]}),
    ("handle-press-side-v3", "handle-pull-side-v3"): (
        ["the side handle", "the handle from the side", "the handle sideways",
         "the handle on the side"],
        {"handle-press-side-v3": ["press {o} down", "push {o} down", "lower {o}",
                                  "press down {o}", "move {o} down", "bring {o} down"],
         "handle-pull-side-v3": ["pull {o} up", "lift {o} up", "raise {o}", "pull up {o}",
                                 "move {o} up", "bring {o} up"]}),
    ("plate-slide-v3", "plate-slide-back-v3"): (
        ["the plate", "the dish", "the flat plate", "the serving plate"],
        {"plate-slide-v3": ["slide {o} into the cabinet", "push {o} into the cabinet",
                            "put {o} in the cabinet", "slide {o} forward into the cabinet",
                            "move {o} into the cabinet", "shove {o} in to the cabinet"],
         "plate-slide-back-v3": ["slide {o} out of the cabinet", "pull {o} out of the cabinet",
                                 "take {o} out of the cabinet", "slide {o} back toward you",
                                 "move {o} out of the cabinet", "draw {o} out to you"]}),
    ("plate-slide-side-v3", "plate-slide-back-side-v3"): (
        ["the plate", "the dish", "the flat plate", "the serving plate"],
        {"plate-slide-side-v3": ["slide {o} sideways into the cabinet",
                                 "push {o} in from the side", "move {o} into the cabinet sideways",
                                 "slide {o} in from the side", "put {o} in the cabinet sideways"],
         "plate-slide-back-side-v3": ["slide {o} sideways out of the cabinet",
                                      "pull {o} out to the side",
                                      "move {o} out of the cabinet sideways",
                                      "slide {o} out to the side",
                                      "take {o} out of the cabinet sideways"]}),
    ("push-v3", "push-back-v3"): (
        ["the puck", "the block", "the disc", "the little block"],
        {"push-v3": ["push {o} to the goal", "push {o} forward to the goal",
                     "slide {o} away to the goal",
                     "shove {o} forward", "push {o} away from you to the goal",
                     "move {o} forward to the target"],
         "push-back-v3": ["pull {o} back to the goal", "pull {o} backward to the goal",
                          "slide {o} back to the goal", "drag {o} back",
                          "pull {o} toward you to the goal",
                          "move {o} backward to the target"]}),
}



def expansions() -> list[tuple[str, str]]:
    """Every ``(task, text)`` the templates make, pair by pair."""
    return [(task, phrase.format(o=obj)) for objects, phrases in PAIRS.values()
            for task, verb_phrases in phrases.items() for phrase in verb_phrases
            for obj in objects]


def kept_expansions() -> list[tuple[str, str]]:
    """The expansions the file holds: those repeating no held-out line (up to case and
    punctuation) and within sentence cosine 0.95 of none."""
    held = [x for lines in load_heldout_sets().values() for _, x in lines]
    made = expansions()
    encoder = TextEncoder("all-MiniLM-L6-v2")
    cosine = (encoder.encode([x for _, x in made]) @ encoder.encode(held).T).max(1)
    seen = {text_key(x) for x in held}
    return [(t, x) for (t, x), c in zip(made, cosine, strict=True)
            if c < 0.95 and text_key(x) not in seen]


def main() -> None:
    catalogue = load_catalogue()
    pairs = {tuple(sorted(p)) for p in catalogue.opposites.items()}
    assert {tuple(sorted(p)) for p in PAIRS} == pairs, "one template per near-opposite pair"
    kept, made = kept_expansions(), len(expansions())
    path = resources.files("lexpol.data") / "pair_texts.tsv"
    with open(str(path), "w") as f:
        f.write(HEADER + "".join(f"{t}\t{x}\n" for t, x in kept))
    print(f"{len(kept)} of {made} pair texts written to {path} "
          f"({made - len(kept)} repeat or are within cosine 0.95 of a held-out line)")


if __name__ == "__main__":
    main()
