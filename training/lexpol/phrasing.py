"""What a task description asks for, less what it says about the start state.

"open the shut door" and "the door is shut: swing it open" ask for door-open, but they also name
door-close's goal ("shut"). A frozen sentence encoder pools every word, and a word mean has no
order, so both features put such a text beside its near-opposite's. :func:`goal_phrasing` drops
the two ways an English imperative names the state it starts from:

- a clause that only describes a thing's state ("the drawer is out", "the door is shut", "water's
  off"); its
  subject then stands in for "it" in the rest ("the drawer is out, shove it home" -> "shove the
  drawer home"), as does an absolute or subordinate clause of that kind ("with the drawer pulled
  out, close it", "once the door is shut, open it"). Where the state holds for a place ("the nut
  is off the peg: put it on"), the place becomes the object of the rest's last particle that has
  none ("put the nut on the peg", "take the puck out of the hole"): it often names the task (a
  hole, a bin, a cabinet). Where the rest names a place of its own ("the block is on the table:
  set it on the shelf") the state's place was only where the thing starts, and goes. A posture
  or a participle before the state belongs to it ("with the nut *resting* on the peg"), and a
  conjunction after it goes with it ("the door is shut, *so* open it"). Those two kinds go only
  where "it" refers back, since "with the stick in the gripper, pull the box" names a tool. A
  clause that says where a thing is ("the button is behind a wall", "the wall is in the way")
  says which task it is, and stays. A state joined to such a description by "and" goes and the
  description stays ("the handle is raised and facing you" -> "the handle is facing you"). A
  copula after a modal or "so" or "until" ends a goal, not a state clause ("the lock should be
  turned so *the door is unlocked*"), and so does one after a goal's label ("*end result:* the
  handle is pressed down");
- a state word between the determiner and the noun of what the verb acts on ("open the *shut*
  door", "close the *pulled-out* drawer"), or in a relative clause after it ("close the drawer
  *that is open*", "slide the window *that's shut* along its track", "the lock *which is turned to
  unlocked*"; not "the puck that's *on the table*": a place). After a preposition a state word
  names the goal ("turn the lock to the *locked* position"), and stays.

It also drops a correction, a clause that says what was done wrong ("no, *you pulled it out*; push
it in", "*last run you opened it*", "*you keep pulling it out*", "wrong way, *that's taking it
apart*") or only that it was wrong ("*wrong direction*"), with a gerund clause that goes on with it
("you keep turning the tap clockwise, *shutting it off*"), its thing standing in for "it" in the
rest, as a state's does (but "last try you *bumped* the wall" says the wall is there, and stays); a
comparison with another task ("*like unlocking the door*, but the other way: lock it", "*same as
the stick push*, except ..."; a compared action's thing stands in for "it", a likeness's does not:
"like a crane game"); and what a text says is *not* there or not to be done, since the encoder
pools "no wall" with "wall" and "not from the side" with "side": a negated thing ("*no wall*
present", "*nothing* in the way", "*with no* obstacle", "the one facing you, *not from the side*",
"*no longer* under it") and a negated imperative ("*don't* sweep it", "*do not* pick it up") or a
contrast ("from the front *rather than* from the side"), up to the next conjunction or the clause's
end. A negated verb of contact stays ("don't *hit* the wall": the wall is there), as does "without"
before a verb ("push it *without lifting* it" says how: along the table).

A change written from its start ("open -> closed", "drawer closed => open", "slide it *from open*
to closed", "*precondition:* peg plugged in; postcondition: ...", "*was:* ... / want: ...") loses
the start's state words. Four rewrites say the goal in the catalogue's words: a goal clause of
motion ("slide the plate sideways *until it leaves* (or *has left*) the cabinet" -> "... *out of*
the cabinet"), a negated state as its opposite ("so the door *is no longer locked*" -> "... *is
unlocked*", "the door *isn't locked*" -> "*is unlocked*", "*shouldn't be* (or *stay*) open" ->
"should be closed"), a wish that a state not hold as a wish for its opposite ("I *don't want* the
door open anymore" -> "I want the door closed", "*no more* (or *enough of*) door hanging open" ->
"door hanging closed"; a negated wish with no state to turn stays: "I don't want the mug left under
the machine" names the mug and the machine), and one spelling for a word spelt several ways
("anticlockwise", "counterclockwise" -> "counter-clockwise": a subword encoder reads "anti" "clock"
"wise" as close to "clockwise", the opposite). When a state holds ("*right now*", "*at the
moment*", "yet") is a degree of it, like "already". Last, a phrasing that still names both sides
of an opposite pair (open and shut, on and off, locked and unlocked, up and down) where only one
side comes right after a goal cue ("window status open, *target* closed", "handle: down now;
*needs to be*: up") loses the other side: that is where things start; a state clause's place is
put in before that, as a clause of its own.

A bug report's account of what happened ("Expected: handle pressed down. *Actual: arm lifts the
handle up.*") goes up to the next label, as do the values of a note's fields before its goal's
("*peg: loose* | *socket: empty* | goal: peg inserted"; "key = value" reads "key: value") and of
a "now:" label where a goal's label follows ("handle *now: bottom*, after: top"). When to stop is
the goal ("finally *stop when* it's open" -> "until it's open"), as is a state reached ("until it
*reaches* the closed position") or a place a thing is not to be at ("the nut *is no longer on*
the peg" -> "*is off* the peg"); a few goals said by how they look read in the catalogue's words
("until it *meets the frame*", "until *the gap is gone*" -> "until it is shut"; "lifted *clear of*
the peg" -> "lifted off the peg"). "It" may be a state clause's subject ("the drawer never budged,
*it's still closed*"), a time phrase may come anywhere in one ("when the door is shut *like it is
now*"), and "and I" begins a clause ("the tap's off *and I* need water"), as does "and should",
which goes on with the state clause's subject ("the drawer is open *and should* be shut" -> "the
drawer should be shut"), and "and it is" does too; "please" before "it's" ends one ("close the
door *pls* its wide open"). A note's field for an absent thing goes ("*wall: none*"), as does what a
thing should not end as ("it *shouldn't end up* in any hole") or what a task is not about ("this
*isn't about* pulling the nut off"); "CCW" and "CW" are spelt out. A state alone ("*currently
shut*", "*pulled open*") after a clause that says how things are is a state clause too, "and
it's" begins a clause and a spaced dash or a parenthesis ends one; "given" begins a state clause
("*given the door is unlocked*; ... then the door is locked"). Where a change starts, said with
a thing, loses its state words ("from *its unlocked position* clockwise to the locked position").

A state clause may open with what the speaker sees ("*oh, I see* the door isn't locked yet",
"*looks like* the tap is on"), or with "starting" and no subject ("*starting tucked in the rack*,
scoot the dish ..."; a place it names is put in as a state clause's is). Why a refused action is
wrong goes with it ("don't turn it anticlockwise, *that undoes it*"). A turn by a clock reads as
its direction ("*same way as the clock*" -> "clockwise", "*the opposite way from a clock*" ->
"counter-clockwise"), a few more looks in the catalogue's words ("should finish standing *ajar*"
-> "open", only after a goal's verb: the training texts name a start "ajar"; "*flush against the
frame*" -> "shut"; "*at the top of its travel*" -> "up"), and "*having left* the cabinet" reads
"out of the cabinet". A note's field set again later ("*faucet: off*; rotate: ccw; faucet: on")
loses its first value's state words, and a hyphenated state after a telegraphic verb goes ("shut
*pulled-out* drawer").

A state may follow a thing alone where a modal's clause comes after ("the faucet, *still turned
off*, should be rotated ..."); an inverted conditional is a state clause ("*should the window be
open*, push it ..."), as is what a verb of perception finds ("whenever *you find the drawer
pushed in*, ..."); a clock's way may be "*the way a clock ticks*", "*against the way* ...",
"*opposite to* ...".

An earlier try's account is a correction ("*the earlier attempt pushed* the handle down", "*last
time the handle only went* halfway"), and neither it nor the robot or its parts stands in for
"it" ("last attempt *the gripper* missed the handle; grab it"). A state may be said with where
the thing stands ("the door is standing wide open *next to the robot*"; not "behind a wall"), a
state clause may follow "and" ("the door is shut *and its lock is set to locked*"), and a place
the rest names already is not put in again ("the nut is threaded onto the peg; work it up until
*the peg* stands bare").

A subordinate clause's "and" before a thing and its copula begins a state clause under the same
subordinator ("since I want to rinse my hands *and the tap is* off, ..."); a state clause's place
stops before a surface ("around an upright peg *on the table*"), and a surface is never put in
where the rest goes ("the plate is on the table: slide it in"); a state clause whose thing the
rest names again goes as one with "it" would ("a nut ... is around the peg; lift *the nut* off").

A text that only says what is wrong and asks for it to be put right ("the drawer is pulled out and
left open *-- fix that*", "the tap is running, *please sort it out*", "the door *has been left*
unlocked. *Sort it out.*") asks for the state's opposite (the last sentence's that has one: "the
coffee is done, *but the mug is under the spout*. Correct it."): it reads as that ("the drawer is
pushed in and left closed"), the state and place words after its copula turned (open/closed,
locked/unlocked, on/off, up/down, in/out, under -> out from under, around -> off); where it says
what should be instead ("the mug is in front of the machine, *not under the spout*", "the door is
closed *when it should be open*"), that is the goal ("the mug should be under the spout"). A text
that says what it wants besides ("...; it *should* have been swept in. Fix it.") or asks for it
first ("... *Push it in* and fix that.") is read by the other rules.

A telegram's "STOP" ends a sentence ("DOOR SHUT *STOP* SWING IT OPEN *STOP*", where a text has two
or more), and a note's state without a copula is a state clause where "it" refers back to it and
the rest names its opposite ("*door shut*, swing it open"; not "faucet off, twist it clockwise",
where the note is the goal). A state may be "*tucked away* inside the cabinet" or "shut *flush
against* the cabinet" (but "against the wall" names the task, and stays).

" / " ends a clause as " - " does ("the drawer is out */* push it back in"); a state clause may
say when it holds ("*currently* the door is shut") and be joined by "and" to a short remark of
its own ("the window is shut *and the room is hot*"; not "... and its lid is lying next to it",
which names a thing "it" may mean); "slid", "swung" and "spun" carry a state as an ``-ed``
participle does ("the window is *slid* shut"); "shut *flat in its frame*" is shut. An order not
to leave a thing in a state or place is that state's clause ("*don't leave the drawer hanging
open*, slide it shut" -> "slide the drawer shut", "don't leave the cup under the coffee machine,
slide it back out" -> "slide the cup back out of the coffee machine").

A note's state may carry a degree ("*door wide open* -- swing that door closed") and a place ("DOOR
WIDE OPEN *ON ITS HINGE*! GET IT CLOSED"), and be followed by the thing's name rather than "it"
("window open, you push, window closed"); before a short order with no thing ("WINDOW SHUT. PUSH
OPEN.") only its state goes. A clock's way may be said in older English ("*against the clock's
course*", "*as the clock hand goeth*", "widdershins", "sunwise"; not "against the clock", which says
how fast), and rarer words for a wall ("bulkhead", "rampart") read "wall"; "*wall-free*" goes, as
"no wall" does. A degree before an attributive state goes with it ("the *presently* shut door"), as
does "been" in a relative clause ("the door *that's been* shut"); a state may say when it held ("the
door was closed *when I walked up to it*"), "inside" alone is "in", and "*when done*" labels a goal.
A clause is no thing: a copula's subject with a modal, "to" or "it" in it ("the robot shall cause
the door to pivot until it stands open and ...") describes no state.

A riddle the thing speaks before its answer goes ("I'm glass in a frame and shut tight; *what am
I?* A window. Push me open." -> "a window. push it open."): it describes where the thing starts,
and the answer names it. A thing that "slips" or "slides" (back, out, ...) "free of" or "clear of"
another comes off it, as one that comes free of it does; "forth from" is "out of"; and a thing
that leaves a peg, a post or the table comes off it rather than out of it ("until it leaves the
peg's tip" -> "off the peg's tip").

A navigator's "*you have arrived:*" labels a goal ("... You have arrived: the door is locked."),
and a clause of a state alone that holds "currently", "presently", "still" or "already" is the
start's wherever it stands ("a lever arm jutting out from its flank, *currently raised*").

A poem's lines (three or more parted by " / ", none a note's field) tell a change in order: a
state word of its first line is where things start, and goes ("*Glass pane shut tight* / slid
along its narrow rail / fresh air rushes in"), and a state clause in its last is where they end,
and stays ("Open pane lets in cold / slid back along its narrow rail / *the chill is shut out*").

The start of an arrow's change loses its copula and posture with its state, quoted or not ('Re:
"the window *is shut*" -> push it open' -> "re the window push it open"; "the door *is hanging
open* -> swing it shut"), and what follows the arrow, unless it starts with one of
:data:`STATE_WORDS` or a degree ("-> open", "-> fully in"), is a clause of its own, parted from the
thing that stays ("coffee machine: button not pressed -> pressed" keeps "pressed").

A state word is a participle in ``-ed`` or one of :data:`STATE_WORDS`; a hyphenated word is one
where each part is a state word, a degree or a posture ("pulled-out", "half-open", "sticking-out";
not "side-mounted" or "ring-shaped": their first part names the task or the thing). These are
rules for imperatives, not a parser: a text none of them matches comes back unchanged, character for
character (so its embedding, and the embedding cache, are those of the original), as does one
they would leave with nothing it asks for ("I don't want the puck in the bin").
"""

from __future__ import annotations

import re
from typing import NamedTuple

__all__ = ["STATE_WORDS", "goal_phrasing", "is_state_word"]

STATE_WORDS = frozenset("open shut ajar flush out in on off up down".split())
"""Words that name a state on their own (participles in ``-ed`` are state words too)."""

_DETERMINERS = frozenset("the a an this that its your my our".split())
_COPULAS = frozenset("is are was were stands sits remains stays looks seems starts begins".split())
_RELATIVES = frozenset("that which".split())
_RELATIVE_COPULAS = frozenset("that's which's".split())
"""A relative with its copula in one word ("the window *that's* shut")."""
_PREPOSITIONS = frozenset("to into toward towards onto in at on from of for over under with by "
                          "until till".split())
_DEGREE = frozenset("already still yet fully partly partially now currently wide halfway half "
                    "completely tight tightly snug snugly deep high low flush and but".split())
"""Words a state predicate may carry besides state words ("is already wide open", "is shut but
unlocked"; "all the way" too, but "in the way" says where a thing is)."""
_HOLDING_NOW = frozenset("currently presently still already".split())
"""Words that make a clause of a state alone the start's ("a lever arm jutting out from its flank,
*currently raised*"): a goal is not said to hold already."""
_ARRIVALS = frozenset("reach reaches reached reaching hits meets".split())
"""Verbs of arriving at a state, which after them names the goal, as after a preposition ("until
it *reaches* the closed position")."""
_PLACE_PARTICLES = frozenset("off on in out".split())
"""State words that may take a place ("the nut is off the peg", "the peg is out of its hole")."""
_STATE_PLACES = frozenset("over into onto under around inside".split())
"""Prepositions besides those particles that a state holds at ("the nut is fitted *over* the peg",
"the mug is *under* the machine"; not "behind": "the button is behind a wall" names the task)."""
_POSTURES = frozenset("lying sitting resting standing sticking hanging".split())
"""Verbs of posture a state predicate may begin with ("the nut is *lying* off the peg", "with the
drawer *sticking* out")."""
_GOAL_PREPOSITIONS = frozenset("to into toward towards onto in at on off out over under inside "
                               "through".split())
"""Prepositions that name where the thing goes ("put it *on the shelf*")."""
_CONJUNCTIONS = frozenset("so and".split())
"""What may join a state clause to the rest ("the door is shut, *so* open it"): it goes with it."""
_SUBORDINATORS = frozenset("once when whenever if since as because now while given".split())
_WHEN_THEN = frozenset("when while before since as".split())
"""What may follow a state to say when it held ("the door was closed *when* I walked up to it")."""
_JOINS_CLAUSES = frozenset("so until till unless then".split()) | {"should", "must", "will", "can"}
"""Words in what comes before a copula that make it no state clause's subject."""

_GOAL_OF_MOTION = {"leaves": ["out", "of"], "exits": ["out", "of"], "enters": ["into"],
                   "left": ["out", "of"], "exited": ["out", "of"], "entered": ["into"],
                   "emerges": ["out"], "emerged": ["out"]}
"""A goal clause's verb of motion, and the preposition that says the same ("until it *leaves* the
cabinet" -> "*out of* the cabinet"; "until it *has left* ...": an auxiliary before it goes too;
"*having left* it sideways" -> "*out of* it sideways")."""
_AUXILIARIES = frozenset("has have had is was".split())
_SPELLINGS = re.compile(r"\b(?:anti-?clockwise|counter ?clockwise|ccw|widdershins)\b")
"""Spellings of "counter-clockwise", the catalogue's."""
_CLOCKWISE = re.compile(r"\b(?:cw|sunwise|deasil)\b")
_WALL = re.compile(r"\b(?:bulkhead|rampart|palisade|parapet)(s?)\b")
"""Rare words for a wall, which the encoder reads as a ship or a castle, not as the wall of the
``-wall`` tasks ("reach round *the bulkhead*", "around *yon rampart*")."""
_WALL_FREE = re.compile(r",? ?\b(?:wall|walls|obstacle|barrier)-free\b")
"""No wall, said as one word ("the open, *wall-free* table"): the encoder hears a wall."""
_CLOCK = (r"(?:(?:a |the )?clock's (?:course|way|direction|path|motion)|(?:a |the )?clock(?:'s "
          r"hands?| hands?)?(?: (?:tick|turn|go|run|move|travel|march|spin|sweep)(?:s|es|eth)?"
          r"(?: round| around)?)?)\b")
_CLOCK_WAYS = ((re.compile(r"\b(?:(?:the )?(?:opposite|other|reverse) (?:way|direction) "
                           r"(?:to|from|of)|against the (?:way|direction)(?: of)?|(?:opposite|"
                           r"contrary) to(?: the (?:way|direction)(?: of)?)?) " + _CLOCK),
                "counter-clockwise"),
               (re.compile(r"\bagainst (?:the |a )?clock's (?:course|way|direction|path|motion|"
                           r"hands?)\b"), "counter-clockwise"),
               (re.compile(r"\b(?:(?:the )?same (?:way|direction) as|(?:in )?the (?:way|"
                           r"direction)(?: of)?) " + _CLOCK), "clockwise"),
               (re.compile(r"\b(?:as|with) (?:the |a )?clock(?:'s)? hands? (?:tick|turn|go|run|"
                           r"move|travel|march|spin|sweep)(?:s|es|eth)?\b"), "clockwise"))
"""A turn's direction said by a clock ("turn it *same way as the clock*", "*against the way a
clock ticks*", "*against the clock's course*", "*as the clock hand goeth*"; not "against the
clock", which says how fast): a comparison the encoder reads as a clock, and no direction."""
_LOOKS = ((re.compile(r"\b((?:finish|finishes|end|ends) (?:up )?(?:standing |sitting |hanging )?|"
                      r"(?:until|till|so) it(?:'s| is| stands) (?:standing )?)ajar\b"), r"\1open"),
          (re.compile(r"\b(?:(?:flush|tight|snug|flat|shut|closed|latched) )+"
                      r"(?:against|with|to|in) (?:the|its) (?:frame|jamb|sill)\b"), "shut"),
          (re.compile(r"\bat (?:the )?(top|bottom) of (?:its|the) (?:travel|range|stroke|slot|"
                      r"track)\b"), lambda m: "up" if m[1] == "top" else "down"),
          (re.compile(r"\b(is|are|sits|sitting|rests|resting|stands|standing|stays|down|up) at "
                      r"(?:the )?(top|bottom)\b(?! of)"),
           lambda m: f"{m[1]} {'up' if m[2] == 'top' else 'down'}"))
"""States said by how they look, in the catalogue's words (a goal "*ajar*": "should finish standing
ajar" -> "... standing open"; "*flush against the frame*" -> "shut", "*at the top of its travel*"
-> "up", "is down *at the bottom*" -> "is down down"; not "the button at the top"). A start "ajar"
stays: the training texts name it so."""
_ITS_STATE = re.compile(r"\bits\b(?= (?:(?:wide|fully|still|already|now) )*(?:open|shut|closed|"
                        r"locked|unlocked|on|off|out|in|up|down)"
                        r"\s*(?:[,.;:!?]|$| (?:and|but|so)\b))")
""""its" for "it's" before a state that ends a clause ("*its* wide open", "its open and ...")."""

_TIME_PHRASES = re.compile(r"\b(?:right now|just now|at the moment|at present|for now|by now|"
                           r"currently|presently|at this point|as of now|as things stand|"
                           r"(?:after|for) all this time|(?:like|as) it is now|overnight)\b")
"""When a state holds ("the window is shut *right now*"): a degree, like "already"."""
_STATES = "locked|unlocked|open|closed|shut|on|off|out|in"
_LEFT_FOUND = frozenset("left found".split())
"""A thing *left* (or *has been left*) or *found* in a state begins a state clause, as a copula
does ("BREAKING: door *left* unlocked overnight, a turn of the lock ordered"); the subject may be
a headline's, with no determiner."""
_NEGATED_STATE = re.compile(
    r"\b(?:(is|are|should|must|will)(?:n't| not| no longer)( be| stay| remain)?|(won't|wont)"
    r"( be)|no longer|not) "
    rf"((?:lying |sitting |standing |sticking |hanging |left )?)({_STATES})\b"
    r"(?! (?:the|a|an|its|of|my|your|this|that|front)\b)")
_PLACED = "(?:(?:sunk|sitting|lying|resting|seated|left|stuck) )?"
_NEGATED_PLACE = re.compile(
    rf"\b(?:(is|are|should be|must be|will be)(?:n't| not| no longer) {_PLACED}(on|in|inside)|"
    rf"(?<!is )(?<!are )(?<!be )no longer {_PLACED}(on|in|inside|under|beneath))\b"
    r"(?= (?:the|a|an|its|my|your|this|that)\b)")
"""A place a thing is said not to be at ("make sure the nut *is no longer on* the peg"): off it
("is off the peg"), or out of it; not under it after a copula ("it isn't under the machine
yet": the negation rule drops that)."""
_AWAY = {"on": "off", "in": "out of", "inside": "out of", "under": "out from under",
         "beneath": "out from under"}


def _opposite_place(match: re.Match) -> str:
    return f"{match[1] or ''} {_AWAY[match[2] or match[3]]}".strip()


_ABSENT_FIELD = re.compile(r"\b[a-z]+\s*[:=]\s*(?:none|no|absent|n/a|nil|false)\b")
"""A note's field for a thing that is not there ("*wall: none*"): the encoder pools it with the
thing."""
_GOAL_IDIOMS = ((re.compile(r"\b(?:until|till) (?:it|the (?:door|window|pane|sash|panel)) "
                             r"(?:meets|met|touches|touched|hits|reaches|reached) (?:the|its) "
                             r"frame\b"),
                  "until it is shut"),
                 (re.compile(r"\b(?:until|till|so) the gap is (?:gone|closed)|,? ?(?:with )?no gap "
                             r"(?:left|remaining)\b"), " until it is shut"),
                 (re.compile(r"\b(comes?|came|is|are|it's|gets?|got|lifted|pulled|raised|slips?|"
                             r"slipped|slides?|slid)( (?:back|backwards?|out|up|sideways|fully|"
                             r"completely|right|well))? (?:free|clear) (?:of|from|above)\b"),
                  r"\1\2 off"),
                 (re.compile(r"\bforth (?:out )?(?:from|of) (?=(?:beneath|under|below)\b)"),
                  "out from "),
                 (re.compile(r"\bforth (?:out )?(?:from|of)\b"), "out of"))
"""Goals said by what they look like, in the catalogue's words ("until it *meets the frame*" ->
"until it is shut", "lifted *clear of* the peg" -> "off the peg")."""
_RIDDLE = re.compile(r"^.*?\bw(?:hat|ho) am i\s*[?!.]+\s*(?=[a-z])")
"""A riddle the thing speaks before its answer and the request ("I'm glass in a frame and shut
tight; *what am I?* A window. Push me open."): it describes the thing and where it starts, so it
goes; the answer names the thing, and the request's "me" and "my" mean it (:data:`_SPOKEN_BY`)."""
_SPOKEN_BY = ((re.compile(r"\bme\b"), "it"), (re.compile(r"\bmy\b"), "its"),
              (re.compile(r"\bi'm\b"), "it's"), (re.compile(r"\bi am\b"), "it is"))
_POEM_LINE = re.compile(r"\s+/\s+")
_SCENE_STATE = re.compile(r"\b(?:(?:left|standing|sitting|hanging) )?(?:open|opened|shut|closed|"
                          r"locked|unlocked|ajar)\b(?! (?:the|a|an|this|that|its|your|my|our|it|"
                          r"them)\b) ?")
"""A poem's lines (three or more parted by " / ", none a note's field) tell a change in order
("Glass pane *shut* tight / slid along its narrow rail / fresh air rushes in"): a state word of
its first line is where things start, and goes (not a verb's: "*open the window* wide / ..."); a
state clause in its last is where they end, and stays ("Open pane lets in cold / slid back along
its narrow rail / *the chill is shut out*")."""
_STOP_WHEN = re.compile(r"\bstop(?:ping)? (?:when|once|as soon as)\b")
"""A motion's end said as when to stop ("finally *stop when* it's open"): "until"; "stop" alone
reads as turning a thing off."""
_OPPOSITE_STATE = {"locked": "unlocked", "unlocked": "locked", "open": "closed",
                   "closed": "open", "shut": "open", "on": "off", "off": "on", "out": "in",
                   "in": "out", "up": "down", "down": "up"}
"""A negated state says its opposite ("so the door is *no longer locked*" -> "is unlocked")."""


_REPAIR = re.compile(
    r"(?:\s*[-–—,.;:!]+)?\s*\b"
    r"(?:(?:please|pls|now|so|and|just|then|go|can you|could you|would you) )*"
    r"(?:fix|sort|correct|repair|remedy|rectify|deal with|take care of|make)"
    r" (?:that|this|it)(?:,? (?:out|up|right|please|pls|now|already|for me|thanks))*\s*[.!?]*\s*$")
"""A request to put right what the text before it says is wrong ("*-- fix that*", "*please sort
it out*", "*can you deal with that?*", "*make it right*", "*fix this, please*")."""
_REPAIR_TURNS = [  # longest phrase first; None: the phrase stays as it is
    (r"out from (?:under|beneath)", "under"), (r"out of", "into"), (r"far off", "close by"),
    (r"in front of", None), (r"(?:in|at) (?:the|its) (?=[\w-]+ position)", None),
    (r"(?:on|off) (?:the |an? )?(?:open |empty )?(?:table|tabletop|surface|bench|counter|floor)|"
     r"(?:on|off) to the side", None),
    (r"(?:on|off) (?:this|that|one|the other|its|either) side", None), (r"an? open", None),
    (r"(?:faces|facing|points|pointing) (?:up|down)", None),
    (r"on (?:its|the) hinges?|on the (?:wrong|other|far|near|same) side", None),
    (r"pulled", "pushed"), (r"pushed", "pulled"), (r"running", "off"),
    (r"unplugged", "plugged"), (r"plugged", "unplugged"), (r"opened|ajar", "closed"),
    (r"raised", "lowered"), (r"lowered", "raised"), (r"inside", "outside"),
    (r"outside", "inside"), (r"into|onto", "out of"), *_OPPOSITE_STATE.items(),
    (r"under|beneath", "out from under"), (r"around", "off")]
"""What a repaired state's words turn into: the negated states' opposites and a few more, each
word turned once."""
_REPAIR_JOINS = re.compile(r"(,\s*|\s+(?:and|while|with|but)\s+)")
"""Where a repaired state's clause may end: a state joined by "and" with no thing of its own
("pulled out *and left open*") is turned too, the rest is not."""
_REPAIR_TURN = re.compile("|".join(rf"(?P<t{i}>\b(?:{said})\b)"
                                  for i, (said, _) in enumerate(_REPAIR_TURNS)))
_INSTEAD = re.compile(r"(?:,\s*|\s+)\b(?:not|instead of|rather than|"
                      r"(?:when|but|though|and|while|where) "
                      r"(?:it|they) (?:should (?:be|end up|stay)|belongs?|needs? to be)) (.+)$")
"""Where a state to repair says what should be instead ("..., *not under the spout*", "closed
*when it should be* open")."""
_STATE_SENTENCES = re.compile(r"[.;!?]+\s+|,?\s+but\s+")
"""A repair follows the state it is about: the last sentence that has one ("The coffee is done,
*but the mug is still under the spout*. Correct it.")."""


def _copula(words: list[str]) -> int | None:
    """Where a state's copula is ("the door *is* open", "the door*'s* open", "the tap *has* been
    left running"), or None."""
    return next((i for i, w in enumerate(words) if w in _COPULAS or w.endswith("'s") or (
        w in ("has", "have", "had") and words[i + 1:i + 2] == ["been"])), None)


def _repaired(text: str) -> str | None:
    """What a text that only says what is wrong asks for, or None where it is not one."""
    request = _REPAIR.search(text)
    if request is None or request.start() == 0:
        return None
    state = text[:request.start()].strip(" ,.;:!-–—")
    sentences = [part for part in _STATE_SENTENCES.split(state) if part.strip(" ,.;:!-–—")]
    if not sentences or _copula(_WORD.findall(sentences[-1])) is None:
        return None  # it asks for something first ("... Use the stick to haul it back and fix it.")
    state = sentences[-1].strip(" ,.;:!-–—")
    found = list(_WORD.finditer(state))
    copula = _copula([m[0] for m in found])
    if copula == 0:
        return None  # it names no state of a thing ("that bug -- fix it")
    said = found[copula]  # the subject's words stay, the predicate's are turned
    subject = state[:said.end() - 2 if said[0].endswith("'s") else said.start()]
    if (instead := _INSTEAD.search(state)) is not None:
        return f"{' '.join(_WORD.findall(subject))} should be {instead[1]}"
    if set(_WORD.findall(text[:request.start()])) & (_MODALS | {"need", "needs", "belongs"}):
        return None  # it says what it wants ("...; it should have been pushed forward. Fix it.")
    predicate = state[len(subject):]
    if _REPAIR_TURN.search(predicate) is None:
        return None  # nothing to turn ("the button hasn't been pressed, fix that")
    out, parts = [], _REPAIR_JOINS.split(predicate)
    for n in range(0, len(parts), 2):
        part = parts[n]
        first = (_WORD.findall(part) or [""])[0]
        if n and not (parts[n - 1].strip() in ("and", ",", "") and (
                is_state_word(first) or first in _POSTURES or first in ("left", "still"))):
            out += parts[n - 1:]  # another thing's state ("... *and the hoop is empty*"): as said
            break
        turned, pos = [], 0
        for m in _REPAIR_TURN.finditer(part):
            turned += [part[pos:m.start()], _REPAIR_TURNS[int(m.lastgroup[1:])][1] or m[0]]
            pos = m.end()
        out += ([parts[n - 1]] if n else []) + turned + [part[pos:]]
    return subject + "".join(out)


_NEGATORS = frozenset("no not nothing nothing's never neither nor without don't dont".split())
_NEGATED_GOALS = frozenset("shouldn't shouldnt mustn't".split())
_ENDINGS = frozenset("end be land finish stay remain fall go".split())
"""What a thing should not end as ("it *shouldn't end* up in any hole") names no goal."""
_CONTACT = re.compile(r"(?:hit|bump|touch|knock|crash|strik|collid|brush|scrap|graz|ran$|run$)")
"""Verbs of contact: what they negate is there ("don't *hit* the wall", "without *bumping* the
barrier"), so the negation says which task it is and stays."""
_WISHES = frozenset("want wants need needs like".split())
"""What a negated wish (that has no state to turn: "I don't want the mug left under the
machine") does not want is where things are now, and names them: it stays."""
_NEGATION_ENDS = frozenset("but and so then instead rather".split())
_NEGATION_LEAD_INS = frozenset("with there there's is are so and but it's careful".split())
"""Words before a negator that go with it ("*with* no wall", "*there's* nothing in the way",
"close it *so* no water comes out")."""


_GOAL_LABELS = frozenset(["end result", "result", "goal", "target", "target state", "end state",
                          "desired state", "wanted", "want", "after", "postcondition", "outcome",
                          "expected", "when done", "once done", "when finished",
                          "once finished", "at the end", "in the end", "you have arrived",
                          "you've arrived", "arrived", "destination", "destination reached",
                          "you have reached your destination"])
"""Labels of a note's goal: the state clause after one is what is wanted ("*target state:* the
handle raised", "*when done,* the handle sits at the bottom", a navigator's "*you have arrived:*
the door is locked"), not where things start."""
_FUNCTION_WORDS = frozenset("i me we us you it they them please just now so and but the a an "
                            "this that".split())
"""Words that ask for nothing on their own: a goal phrasing of these only is no goal."""


_NOT_GERUNDS = frozenset("bring swing string spring fling sling wring ring sing thing king "
                         "nothing something anything everything ceiling".split())


def _is_gerund(word: str) -> bool:
    """Whether ``word`` is a verb's -ing form ("pulling", not "swing" or "string")."""
    return len(word) > 4 and word.endswith("ing") and word not in _NOT_GERUNDS


def _less_negations(words: list[str]) -> list[str]:
    """``words`` less what they say is not there or not to be done (see the module doc): from a
    negator and the words that lead into it up to the next conjunction or the clause's end."""
    out = list(words)
    i = 0
    while i < len(out):
        n = 2 if out[i:i + 2] in (["do", "not"], ["rather", "than"], ["instead", "of"]) else 1
        follows = out[i + 1] if i + 1 < len(out) else ""
        if n == 1 and out[i] not in _NEGATORS and not (
                out[i] in _NEGATED_GOALS and follows in _ENDINGS
                or out[i].endswith("n't") and follows == "about"):  # "this *isn't about* ..."
            i += 1
            continue
        j = i + n + (out[i] == "no" and out[i + 1:i + 2] == ["longer"])
        follows = out[j] if j < len(out) else ""
        if (_CONTACT.match(follows) or out[i] == "without" and _is_gerund(follows)
                or follows in _WISHES and out[i] in ("don't", "dont", "do", "never")):
            i = j
            continue
        end = next((k for k in range(j, len(out)) if out[k] in _NEGATION_ENDS), len(out))
        start = i
        while start > 0 and out[start - 1] in _NEGATION_LEAD_INS:
            start -= 1
        if start == 1 and out[i].startswith("nothing"):
            start = 0  # "unlatch nothing": the verb goes with its negated object
        out = out[:start] + out[end:]
        i = start
    return out


_IRREGULAR_PAST = frozenset("took put did went made left got brought drew threw swung spun set "
                            "shut ran stuck swept slid held broke bent tore fell caught".split())
_CORRECTION_OPENERS = frozenset("no nope oops wait wrong way direction one the other last time run "
                                "try earlier before again just reversed round around redo retry do "
                                "it opposite reverse previous attempt".split())
"""Words a correction may open with ("*no, wrong way*, you pulled it out", "*last time* you
opened it"); a clause of these alone says nothing of the task ("*redo it*", "*the other way
round*")."""


_ATTEMPTS = frozenset("attempt attempts try trial video clip".split())
"""What an account of an earlier try may have as its subject ("the earlier *attempt* pushed the
handle down"; not "the arm": "the arm lifted the handle up" may be a demonstration to copy)."""
_EARLIER = frozenset("last earlier before previous previously".split())
_ROBOT = frozenset("robot arm gripper fingers claw hand".split())
"""The robot and its parts: never what "it" means in the rest."""


def _is_correction(words: list[str]) -> bool:
    """Whether a clause says what was done wrong ("you pulled it out", "last run you opened it",
    "that's taking it apart") or only that it was wrong ("wrong direction")."""
    for i, w in enumerate(words):
        follows = next((x for x in words[i + 1:] if x not in ("just", "already", "only")), "")
        past = follows in _IRREGULAR_PAST or len(follows) > 3 and follows.endswith("ed")
        earlier = i > 0 and words[i - 1] in _DETERMINERS and bool(set(words[:i]) & _EARLIER)
        if past and (w in ("you", "you've", "it", "someone", "somebody") or w in _ATTEMPTS
                     or earlier):  # "*the earlier attempt pushed* it", "*last time the handle
            # went* halfway"
            return not _CONTACT.match(follows)  # "you ran into the wall": the wall is there
        if w == "you" and follows in ("keep", "always"):  # "you keep pulling it out"
            return True
        if w in ("that's", "you're", "it's") and _is_gerund(follows):
            return True
        if w not in _CORRECTION_OPENERS:
            return False
    return True


_COMPARISON = re.compile(r"(?:just |much |exactly )?(?:like|unlike|similar to|(?:the )?same as|"
                         r"(?:the )?(?:opposite|reverse) of|as with)\b")
"""How a comparison with another task opens ("*like* unlocking the door, but the other way: ...",
"*the opposite of* shutting the faucet off: ...")."""
_OBJECT_ENDS = frozenset("only just straight further farther deeper harder higher lower wider "
                         "closer tighter back again instead too more less all way away along "
                         "across around toward towards over forward sideways clockwise "
                         "counter-clockwise left right upward downward head-on".split())


_PHRASE_ENDS = (_PREPOSITIONS | _GOAL_PREPOSITIONS | _OBJECT_ENDS | _DETERMINERS
                | frozenset("beside behind near next past above below between against".split()))
"""Words that end a noun phrase ("the nut *beside* the peg", "the dial *a* quarter")."""


def _object_of(words: list[str]) -> list[str] | None:
    """The determiner and head noun of the first noun phrase in ``words`` ("the drawer"; "the
    wall version" -> "the version": a modifier may name the other task), not counting the
    comparison's own ("*the* opposite of ..."); None where the object is "it" ("you slid *it* along
    the table": the table is no object; "*it* twisted the tap": the robot, the subject)."""
    for i, w in enumerate(words):
        if w in ("it", "them") and i > 0:
            return None
        if w not in _DETERMINERS or words[i + 1:i + 2] in (["opposite"], ["reverse"], ["same"],
                                                            ["other"]):
            continue
        phrase = [w]
        for x in words[i + 1:i + 3]:
            if x in _PHRASE_ENDS or len(phrase) > 1 and (
                    is_state_word(x) or _is_gerund(x) or x in _IRREGULAR_PAST
                    or x in _DEGREE):  # "the drawer *out*", "the handle *only went* ..."
                break
            phrase.append(x)
        if len(phrase) > 1 and phrase[-1] not in _ATTEMPTS | _ROBOT:  # "*the earlier attempt*
            return [phrase[0], phrase[-1]]  # pushed it", "*the gripper* missed the handle"
    return None


def _acts_on(compared: re.Match, words: list[str]) -> bool:
    """Whether a comparison is with an action on a thing ("like *unlocking* the door"), whose
    thing the rest's "it" means, not with a likeness ("like a crane game")."""
    after = words[len(compared[0].split()):]
    return bool(after) and _is_gerund(after[0])


_CLAUSE_BREAK = re.compile(r"\s*(?:[,:;.!?]+|\s\(|\)(?=[\s,.;:!?])|\s[-–—/]+\s|"
                           r"\b(?:please|pls|plz)\b(?= (?:it's|it is)\b)|"
                           r"\bthen\b(?! (?:the|its) [a-z' -]+? (?:is|are) )|"
                           r"\band\b(?= (?:i|we|i'd|i'm|it's|it is|should|must|needs|ought)\b|"
                           r" (?:the|its) (?:[a-z'-]+ ){1,3}(?:is|are) (?:set|turned|switched) "
                           r"to\b))\s*")
"""Where a clause ends (a parenthesis too, but not one inside an arrow: "--(cw)-->"); "then"
begins one unless a state follows it ("*then the door is locked*": where things end), and
"please" ends one before "it's" ("close the door *pls* it's wide open")."""
_MODALS = frozenset("should must needs ought".split())
"""What a clause may begin with that goes on with the subject of the state clause before it ("the
lock is unlocked *and should* end up locked")."""
_WORD = re.compile(r"[a-z']+(?:-[a-z']+)*")
_TELEGRAM_STOP = re.compile(r"\s*\bSTOP\b[.!]?")
"""A telegram's full stop ("DOOR SHUT STOP SWING IT OPEN STOP"), where a text has two or more."""
_NOTED_THINGS = frozenset("door drawer window faucet tap water lock".split())
_NOTED_STATES = {"open": {"shut", "closed"}, "shut": {"open"}, "closed": {"open"},
                 "locked": {"unlocked"}, "unlocked": {"locked"}, "on": {"off"}, "off": {"on"}}
"""A note's state without a copula ("*door shut*, swing it open"), by its opposites: a state clause
where "it" refers back to it and the rest names an opposite (not "faucet off, twist it clockwise":
a goal); only these things and states, since "push in" or "drawer open" are orders."""


def _is_noted_state(words: list[str], rest: list[str]) -> bool:
    """Whether ``words`` are a note's state without a copula (:data:`_NOTED_THINGS`), its thing
    and state with degrees between ("*door wide open* -- swing that door closed"), where the rest
    names an opposite and refers back to the thing by "it" or its name, or is a short order
    ("window open, you push, window closed", "WINDOW SHUT. PUSH OPEN.")."""
    if len(words) >= 5 and words[-3] in ("on", "in", "at") and words[-2] in _DETERMINERS:
        words = words[:-3]  # "DOOR WIDE OPEN *ON ITS HINGE*! GET IT CLOSED"
    if len(words) < 2 or words[0] not in _NOTED_THINGS or any(
            w not in _DEGREE or w in _CONJUNCTIONS | {"but"} for w in words[1:-1]):
        return False
    return bool(_NOTED_STATES.get(words[-1], set()) & set(rest)) and (
        "it" in rest or words[0] in rest or len(rest) <= 3)


def is_state_word(word: str) -> bool:
    """Whether ``word`` names a state (a hyphenated one: each of its parts a state word, a degree
    or a posture, one of them a state word)."""
    parts = word.split("-")
    if len(parts) > 1:  # "pulled-out", "half-open"; not "side-mounted": the side names a task
        return all(_is_state_part(p) or p in _DEGREE or p in _POSTURES for p in parts) and any(
            map(_is_state_part, parts))
    return _is_state_part(word)


_STATE_PARTICIPLES = frozenset("slid swung spun".split())
"""Participles not in ``-ed`` that a state may carry ("the window is *slid* shut")."""


def _is_state_part(word: str) -> bool:
    return word in STATE_WORDS or word in _STATE_PARTICIPLES or (
        len(word) > 3 and word.endswith("ed"))


def _is_state_predicate(words: list[str]) -> bool:
    text = _TIME_PHRASES.sub("", " ".join(words).replace("all the way", ""))  # degrees
    text = re.sub(r"^(?:set|switched) to ", "", text)  # "its lock is *set to* locked"
    if " the way" in f" {text}":
        return False  # "in the way", "out of the way": where a thing is
    rest = [w for w in text.split() if w not in _DEGREE and w not in _POSTURES]
    if rest[-1:] in (["inside"], ["outside"]):
        rest[-1] = rest[-1][:-4]  # "the plate's *inside*": in, with no place said
    return bool(rest) and all(is_state_word(w) for w in rest)


def _placed_state(words: list[str]) -> list[str] | None:
    """The place of a state word that holds for one ("off *the peg*", "out of *its hole*"), or
    None where ``words`` are not such a predicate."""
    if "and" in words:  # "mounted on the side and down": a place, then a state
        cut = words.index("and")
        if not _is_state_predicate(words[cut + 1:]):
            return None
        words = words[:cut]
    rest = [w for w in words if w not in _DEGREE and w not in _POSTURES]
    if rest[1:2] == ["away"] and is_state_word(rest[0]):
        del rest[1]  # "tucked away inside the cabinet"; not "far away"
    while rest and rest[0] not in _PLACE_PARTICLES and is_state_word(rest[0]):
        rest = rest[1:]  # "seated on the peg"
    if len(rest) < 3 or rest[0] not in _PLACE_PARTICLES | _STATE_PLACES:
        return None
    place = rest[2:] if rest[1] == "of" else rest[1:]
    place = place[:next((k for k, w in enumerate(place) if k >= 2 and w in _PREPOSITIONS
                         and set(place[k + 1:k + 3]) & _SURFACES), len(place))]
    if (len(place) >= 2 and place[0] in _DETERMINERS and place[-1] != "way"
            and not any(w in _COPULAS or w in _PREPOSITIONS for w in place)):
        return place
    return None


_NEAR = re.compile(r" ?\b(?:next to|beside|near|close to|in front of|to the (?:left|right) of|"
                   r"flush against) (?:the|you|your|a|it)\b")
"""Where a thing stands beside a state ("the door is standing wide open *next to the robot*"):
the clause only describes the scene (not "behind a wall" or "against the wall": that names the
task)."""


_SURFACES = frozenset("table tabletop surface bench counter floor".split())
"""What things stand on: a place of these is where a thing starts, not where it goes ("around an
upright peg *on the table*"; "the plate is on the table: slide it in" is not "in the table")."""


class _StateClause(NamedTuple):
    subject: list[str]
    """What the clause describes; it stands in for "it" in the rest."""
    place: list[str]
    """Where the state holds, kept since it often says which task ("in *the cabinet*")."""
    needs_it: bool
    """Whether the clause may go only if "it" refers back to it: a place or an absolute clause
    without one may name a tool ("with the stick in the gripper, pull the box")."""


def _left_as_copula(words: list[str]) -> list[str]:
    """A thing *left*, *has been left* or *found* in a state said with a copula ("door left
    unlocked overnight" -> "the door is unlocked"), or ``words`` as they are."""
    for i in range(1, min(len(words) - 2, 5)):
        if words[i:i + 3] in (["has", "been", "left"], ["have", "been", "left"]):
            words = words[:i] + words[i + 2:]  # "the door *has been left* unlocked": "left"
            break
    left = next((i for i, w in enumerate(words[:4]) if w in _LEFT_FOUND), None)
    if not left or left + 1 == len(words) or words[left + 1] in _DETERMINERS:
        return words
    if any(w in _FUNCTION_WORDS or w in _COPULAS or w in _PREPOSITIONS or w in _AUXILIARIES
           or w.endswith("'s") or w == "been"
           for w in words[1 if words[0] in _DETERMINERS else 0:left]):
        return words  # not a thing before it ("turn it left", "it's been left")
    ends = [n for n, w in enumerate(words) if n > left and w in _SUBORDINATORS]
    state = words[left + 1:ends[0] if ends else None]  # "left open *as rain approaches*"
    if len(state) > 1 and _is_gerund(state[0]) and is_state_word(state[1]):
        state = state[1:]  # "found *swinging* open"
    return ([] if words[0] in _DETERMINERS else ["the"]) + words[:left] + ["is"] + state


def _state_clause(words: list[str]) -> _StateClause | None:
    """A clause that only describes a thing's state ("the drawer is out", "the nut is off the
    peg"), also an absolute or subordinate one ("with the drawer pulled out", "once the door is
    shut"), or None."""
    if _TIME_PHRASES.search(joined := " ".join(words)):  # "right now the door's lock is open"
        words = _TIME_PHRASES.sub("", joined).split()
    if (lead := _SCENE_LEAD_IN.match(" ".join(words))) is not None:
        words = words[len(lead[0].split()):]
    if words and words[0] in _STARTS:  # "starting tucked in the rack": no subject, no copula
        rest = words[1:]
        if rest[:1] in (["out"], ["off"]) and rest[1:2] and rest[1] not in _DETERMINERS:
            rest = rest[1:]  # "starting out closed"
        if rest and _is_state_predicate(rest):
            return _StateClause([], [], False)
        place = _placed_state(rest) if rest else None
        return None if place is None else _StateClause([], place, False)  # where it starts
    words = _left_as_copula(words)
    if words[:2] == ["now", "that"]:
        words = words[2:]
    elif words and words[0] in _SUBORDINATORS:
        words = words[1:]
    elif words[:1] == ["should"] and "be" in words[3:]:  # "should the window be open, ..."
        be = words.index("be")
        words = words[1:be] + ["is"] + words[be + 1:]
    if words[:2] in _PERCEPTIONS and not set(words) & _COPULAS:
        words = ["with"] + words[2:]  # "whenever you find the drawer pushed in": no copula
    if words and words[0] == "with":  # an absolute clause: no copula
        words = words[1:]
        if len(words) >= 3 and words[0] in _DETERMINERS:
            for i in range(2, len(words)):
                if _is_state_predicate(words[i:]):  # "with *a* handle sticking out": no stand-in
                    subject = words[:i] if words[0] not in ("a", "an") else []
                    return _StateClause(subject, [], True)
                if words[0] not in ("a", "an") and (place := _placed_state(words[i:])):
                    return _StateClause(words[:i], place, True)  # not "with *a* handle on it"
        return None
    if not words:  # a clause of a time phrase only ("drawer out, now")
        return None
    if words[0] in _POSTURES and _is_state_predicate(words):
        return _StateClause([], [], False)  # "there's a handle facing the robot, *resting down*"
    bare = words[0] not in _DETERMINERS  # a subject of one word: "water's off", "tap is on"
    if len(words) < (2 if bare else 3):
        return None
    copula = bool(set(words) & _COPULAS)  # "the door's lock is open": the copula's subject
    for i, w in enumerate(words):
        if w in _COPULAS:
            subject, predicate = words[:i], words[i + 1:]
        elif w in _RELATIVE_COPULAS and not copula:  # "the plate that's in the cabinet"
            subject, predicate = words[:i], words[i + 1:]
        elif w.endswith("'s") and not copula:  # "the drawer's open"
            subject, predicate = words[:i] + [w[:-2]], words[i + 1:]
        else:
            continue
        if len(subject) < (1 if bare else 2):
            continue
        if "and" in subject:
            return None  # two clauses ("the handle points sideways and is down")
        if set(subject) & _JOINS_CLAUSES:
            return None  # the copula's clause is the goal of another ("turn the lock *so* the
            # door is unlocked"), or its verb comes first ("the lock should be turned ... *so*")
        if subject == ["it"] and bare:  # "the drawer never budged, *it's still closed*"
            if _is_state_predicate(predicate):  # nothing to stand in for "it" in the rest
                return _StateClause([], [], False)
            place = _placed_state(predicate)  # "*it's parked under the spout* right now"
            return None if place is None else _StateClause([], place, False)
        if bare:
            if len(subject) > 1 or subject[0] in _DETERMINERS:
                return None  # a copula later ("push it until it is shut")
            subject = ["the", *subject]  # it stands in for "it": "turn the water on"
        if _is_state_predicate(predicate):
            return _StateClause(subject, [], False)
        when = next((k for k, w in enumerate(predicate) if k and w in _WHEN_THEN), None)
        if when is not None and _is_state_predicate(predicate[:when]):
            return _StateClause(subject, [], False)  # "the door was closed *when I walked up*"
        if (near := _NEAR.search(" ".join(predicate))) is not None and _is_state_predicate(
                predicate[:len(" ".join(predicate)[:near.start()].split())]):
            return _StateClause(subject, [], True)  # "... is standing open *next to the robot*"
        place = _placed_state(predicate)
        return None if place is None else _StateClause(subject, place, True)
    return None


def _is_noun_phrase(words: list[str]) -> bool:
    """Whether a clause is a thing alone ("*the faucet*, still turned off, should be ..."), whose
    state may follow as a clause of its own (before a modal's clause: "the button, pressed" is
    the goal)."""
    return 2 <= len(words) <= 4 and words[0] in _DETERMINERS and not any(
        w in _COPULAS or w in _PREPOSITIONS or is_state_word(w) or w.endswith("'s")
        for w in words[1:])


def _less_state_conjuncts(words: list[str]) -> tuple[list[str], list[str]] | None:
    """A clause whose predicate joins a state to a description by "and" ("the handle is raised
    and facing you"), as ``(the clause less the state, its subject)``: "the handle is facing
    you", "the handle faces you" (from "is pressed down and faces you"); None for any other."""
    if len(words) < 5 or words[0] not in _DETERMINERS:
        return None
    i = next((i for i, w in enumerate(words) if w in _COPULAS), None)
    if i is None or i < 2 or i > 5 or "and" not in words[i + 1:] or set(words[:i]) & (
            _JOINS_CLAUSES | _MODALS | {"it", "to"}):
        return None  # not a thing's ("the robot shall cause the door to ... until it stands")
    conjuncts, current = [], []
    for w in words[i + 1:]:
        if w == "and":
            conjuncts.append(current)
            current = []
        else:
            current.append(w)
    conjuncts.append(current)
    if not all(conjuncts) or any(c[0] in _DETERMINERS or set(c) & _COPULAS for c in conjuncts):
        return None  # a clause joined on ("the box is open and the lid is off")
    kept = [c for c in conjuncts if not _is_state_predicate(c)]
    if not kept or len(kept) == len(conjuncts):
        return None
    rest = " and ".join(" ".join(c) for c in kept).split()
    verb = [words[i]] if _is_gerund(rest[0]) or rest[0] in _PREPOSITIONS else []
    return words[:i] + verb + rest, words[:i]


def _relative_state_end(words: list[str], i: int) -> int:
    """Where a relative clause at ``words[i]`` that only describes a state ends ("that is open",
    "*that's shut* along its track", "which is already pulled out"), or ``i`` where none starts;
    not where its state word takes a place ("that's on the table")."""
    if i == 0:
        return i  # "that's open: close it": a pronoun, not a relative
    if words[i] in _RELATIVE_COPULAS:
        start = i + 1
    elif words[i] in _RELATIVES and words[i + 1:i + 2] and words[i + 1] in _COPULAS:
        start = i + 2
    else:
        return i
    for end in range(len(words), start, -1):
        state = [w for w in words[start:end]  # "turned *to* unlocked", "that's *been* shut"
                 if w not in ("to", "at") and not (w == "been" and start == i + 1)]
        if _is_state_predicate(state) and (
                end == len(words) or words[end] not in _DETERMINERS and words[end] != "of"):
            return end
    return i


def _drop_state_modifiers(words: list[str], subject: list[str] | None) -> list[str]:
    out: list[str] = []
    i = 0
    while i < len(words):
        w = words[i]
        if (end := _relative_state_end(words, i)) > i:
            i = end  # "... the drawer that is open", "the window that's shut along its track"
            continue
        i += 1
        if w == "it" and subject:
            out.extend(subject)
            continue
        attributive = (i < len(words) and out and out[-1] in _DETERMINERS
                       and not (len(out) > 1 and out[-2] in _PREPOSITIONS | _ARRIVALS)
                       or out == words[:1] and i < len(words) and "-" in w
                       and not is_state_word(words[i]) and words[i] not in _PREPOSITIONS
                       and words[i] not in _DETERMINERS)  # "shut *pulled-out* drawer"
        if attributive and is_state_word(w):
            continue
        if (attributive and (w in _DEGREE or w == "presently") and w not in _CONJUNCTIONS
                and is_state_word(words[i]) and i + 1 < len(words)
                and words[i + 1] not in _PREPOSITIONS | _DETERMINERS):
            continue  # "the *presently* shut door", "the *wide* open window": its state's degree
        out.append(w)
    return out


def _opposite_state(match: re.Match) -> str:
    verb = "will" if match[3] else match[1]
    be = (match[2] or match[4] or "").strip()
    return " ".join(filter(None, [verb, be, match[5].strip(), _OPPOSITE_STATE[match[6]]]))


_NEGATED_WISH = re.compile(
    r"\b(?:(?:don't|dont|do not|no longer|never) (want|need|like)|no more|(?:enough|tired|sick)"
    r" of)\b([^,:;.!?]*?)"
    rf"\b({_STATES}|up|down)\b(?! (?:the|a|an|its|of|my|your|this|that)\b)"
    r"( any ?more| any longer)?")
"""A wish that a state not hold says the opposite is wanted ("I don't want that door standing
open anymore" -> "I want that door standing closed")."""


def _opposite_wish(match: re.Match) -> str:
    return f"{match[1] or ''}{match[2]} {_OPPOSITE_STATE[match[3]]}".strip()


_NOT_LEFT = re.compile(r"\b(?:don't|dont|do not|never) (?:leave|keep) "
                       r"(?=(?:the|that|this|its|your|my) )")
_LEFT_AT = _PLACE_PARTICLES | _STATE_PLACES | {"behind", "stuck"}


def _not_left(text: str) -> str:
    """``text`` with an order not to leave a thing in a state as that state's clause ("*don't
    leave the drawer* hanging open, slide it shut" -> "the drawer is hanging open, ..."), which
    names the state it starts from and, for "it" in the rest, the thing; unchanged where no state
    or place follows the thing's first three words."""
    for match in reversed(list(_NOT_LEFT.finditer(text))):
        words = text[match.end():].split(" ")
        for n in range(2, min(5, len(words))):
            after = words[n].strip(",;.!?")
            if is_state_word(after) or after in _POSTURES or after in _LEFT_AT:
                text = text[:match.start()] + " ".join(words[:n] + ["is"] + words[n:])
                break
    return text


_SCENE_LEAD_IN = re.compile(r"(?:(?:oh|ah|ok|okay|hmm|well|hey) )*(?:i (?:can )?(?:see|notice)|"
                            r"(?:it )?(?:looks|seems) like|i think)(?: that)? ")
"""What may open a state clause and says only that the speaker sees it ("*oh, I see* the door
isn't locked yet")."""
_PERCEPTIONS = [[who, verb] for who in ("you", "i", "we")
                for verb in ("find", "see", "notice", "spot")]
"""A subject and a verb of perception, whose object's state is a state clause without a copula
("whenever *you find* the drawer pushed in, ...")."""
_STARTS = frozenset("starting beginning".split())
"""Participles that open a state clause without a subject ("*starting* tucked in the rack, ...")."""
_REASONS = frozenset("that which this".split())
_REASON_VERBS = frozenset("would will could just only".split())


def _is_reason(words: list[str]) -> bool:
    """Whether a clause says why an action is wrong ("*that undoes it*", "*that's* the wrong way",
    "*which would* unlock it"), not what to do ("*this time* move it in")."""
    if words[0] in ("that's", "that'd", "that'll", "which'd"):
        return True
    verb = words[1] if len(words) > 1 else ""
    return words[0] in _REASONS and (verb in _REASON_VERBS or len(verb) > 3 and verb.endswith("s")
                                     and not verb.endswith("ss"))


_ARROW = re.compile(r"\s*(?:->|=>|→|⟶|-->)\s*")
_BARE_STATE = re.compile(rf"[\s\"']*(?:{'|'.join(sorted(STATE_WORDS | _DEGREE))})\b")
"""What follows an arrow when it starts with one of :data:`STATE_WORDS` or a degree ("-> open",
"-> fully in"): the thing before the arrow takes it; anything else ("-> pressed", "-> push it
open") is a clause of its own, parted from that thing by a comma."""
_FROM_STATE = re.compile(rf"\bfrom (?:(?:fully|partly|wide|all the way) )?(?:{_STATES}) (?=to\b)")
"""A start state said as where a change starts ("from open to closed")."""
_FROM_PLACE = re.compile(r"\bfrom ((?:its|the) (?:[a-z'-]+ ){0,3}?"
                         r"(?:locked|unlocked|open|closed|shut)\b(?: [a-z'-]+){0,3}?)(?= to\b)")
"""Where a change starts, said with a thing ("from *its unlocked position* clockwise to the
locked position"): its state words go."""
_START_LABEL = re.compile(
    r"\b(?:precondition|before|was|current(?:ly)?|initial(?:ly)?(?: state)?|start(?:ing)?"
    r"(?: state)?|from|(?:now|is|are)(?=\s*:.*\b(?:after|want|wanted|goal|target|desired|"
    r"should)\b))"
    r"\s*:\s*(.*?)(?=[;/|.]|\b(?:postcondition|after|want|goal|target|to|desired|end state|should"
    r"(?: be)?)\s*:|$)")
"""A note's label for the start state, and what it labels ("*precondition: peg plugged in*;
postcondition: ...", "*was: ball on the table* / want: ..."; "now:" where a goal's label follows:
"handle *now: bottom*, after: top"; "drawer *is: pulled out* | should be: pushed in")."""
_ACTUAL = re.compile(r"\b(?:actual(?:ly)?|observed)(?: result| outcome| behaviou?r)?\s*:[^:]*?"
                     r"(?=\b[a-z]+(?: [a-z]+)?\s*:|$)")
"""A bug report's account of what went wrong ("Expected: handle pressed down. *Actual: arm lifts
the handle up instead.* Note: ..."): the start, or the opposite, of what is asked; up to the next
label."""
_START_POSITIONS = frozenset("top bottom high low flowing running loose empty bare".split())
"""What a start label may name besides state words ("now: *bottom*", "peg: *loose*")."""
_EQUALS = re.compile(r"\s*(?<![=<>-])=(?![=>])\s*")
"""A note's "key = value" ("mug pos = out front"), read as "key: value"."""
_GOAL_FIELD = re.compile(r"\b(?:want(?:ed)?|target(?: state)?|goal|desired(?: state)?|after|"
                         r"should be|end state|postcondition|expected)\s*:")
_FIELD = re.compile(r"\b([a-z][a-z' -]{0,30}?)\s*:\s*([^:;|,./]*)")
"""A note's field: the fields before its goal's are where things start ("peg: *loose* | socket:
*empty* | goal: peg inserted", "tap: *flowing*, wanted: closed")."""


_OPPOSITE_SIDES = (({"open", "opened"}, {"closed", "shut"}), ({"on"}, {"off"}),
                   ({"locked"}, {"unlocked"}), ({"up", "raised"}, {"down", "lowered"}))
"""The two sides of each pair of opposite states (not "top" and "bottom": "the *top* button")."""
_GOAL_CUES = frozenset("want wanted wants need needs needed target goal desired aim should be "
                       "after finally expected outcome result".split())
"""Words that put a state named right after them (within three words) as the goal: "drawer
currently shut, *wanted* slid open", "handle: down now; *needs to be*: up"."""
_PHRASAL_UP = frozenset("end ends ended ending pick picks picked picking".split())
"""Words before "up" that make it part of a verb, not a state ("end up", "pick up")."""


def _cues(before: list[str]) -> bool:
    """Whether the words ``before`` a state put it as the goal: a goal cue, and no negation
    ("the handle *shouldn't be* raised" says where it is)."""
    return any(w in _GOAL_CUES for w in before) and not any(
        w in _NEGATORS or w.endswith("n't") for w in before)


def _less_uncued_opposite(words: list[str], clause: list[int]) -> list[str]:
    """``words`` less the start side of an opposite pair they name both sides of, where only the
    other side follows a goal cue (:data:`_GOAL_CUES`): "window status open target closed" ->
    "window status target closed". A cue marks the last state of the pair within three words of
    the first it precedes, in its clause (``clause``: each word's clause number; "expected: open
    window slid *shut*"). Both sides cued, or neither: unchanged. A particle before a determiner
    is a preposition ("*on* the target"), and "end up" or "pick up" names no state."""
    def states(side: set[str]) -> list[int]:
        return [i for i, w in enumerate(words) if w in side
                and (i + 1 == len(words) or words[i + 1] not in _DETERMINERS
                     or w not in _PLACE_PARTICLES | {"up", "down"})
                and not (w == "up" and i and words[i - 1] in _PHRASAL_UP)]

    drop: set[int] = set()
    for sides in _OPPOSITE_SIDES:
        found = [states(side) for side in sides]
        if not all(found):
            continue
        cued = [False, False]
        at = sorted((i, k) for k, side in enumerate(found) for i in side)
        for i, k in at:
            if _cues(words[max(0, i - 3):i]):  # binds to the last state of the pair it begins
                later = [kj for j, kj in at  # "expected: open window slid shut"
                         if i < j <= i + 3 and clause[j] == clause[i]]
                cued[later[-1] if later else k] = True
        if cued[0] != cued[1]:
            drop |= set(found[1 if cued[0] else 0])
    return [w for i, w in enumerate(words) if i not in drop]


def _things_only(text: str, also: frozenset[str] = frozenset()) -> str:
    """``text`` less its state words, degrees and the words ``also`` (punctuation around a word
    aside)."""
    return " ".join(w for w in text.split() if not (
        is_state_word(bare := w.strip(",.()\"")) or bare in _DEGREE or bare in also))


def _less_repeated_fields(text: str) -> str:
    """``text`` less the state words of a note's field that a later field of the same name sets
    again ("*faucet: off*; rotate: ccw; faucet: on"): the first is where things start."""
    fields = list(_FIELD.finditer(text))
    last = {m[1].strip(): m.start() for m in fields}
    out, at = [], 0
    for m in fields:
        if last[m[1].strip()] != m.start():
            out += [text[at:m.start(2)], _things_only(m[2], _START_POSITIONS), " "]
            at = m.end(2)
    return "".join(out) + text[at:]


def _less_start_of_change(text: str) -> str:
    """``text`` less the start of a change it writes as ``A -> B`` (the state words of ``A``'s
    clause go with the arrow; its thing stays: "drawer closed -> open" -> "drawer open"), as
    "from A to B" ("slide it from open to closed" -> "slide it to closed") or as a labelled note
    ("precondition: peg plugged in; postcondition: ..." -> "peg; postcondition: ...")."""
    text = _less_repeated_fields(_ACTUAL.sub("", _EQUALS.sub(": ", text)))
    if (goal := _GOAL_FIELD.search(text)) is not None:
        start = _FIELD.sub(lambda m: f"{m[1]}: {_things_only(m[2], _START_POSITIONS)} ",
                           text[:goal.start()])
        text = start + text[goal.start():]
    text = _START_LABEL.sub(lambda m: _things_only(m[1], _START_POSITIONS) + " ",
                            _FROM_PLACE.sub(lambda m: "from " + _things_only(m[1]),
                                            _FROM_STATE.sub("", text)))
    while (arrow := _ARROW.search(text)) is not None:
        before, after = text[:arrow.start()], text[arrow.end():]
        cut = max((m.end() for m in _CLAUSE_BREAK.finditer(before)), default=0)
        kept = _things_only(before[cut:], _COPULAS | _POSTURES | {"been", "isn't"})
        parted = kept and not _BARE_STATE.match(after)
        text = before[:cut] + kept + (", " if parted else " " if kept else "") + after
    return text


_SUPPORTS = frozenset("peg peg's post post's pin pin's rod rod's spindle shaft stud table".split())
"""What a thing comes off rather than out of ("until it *leaves the peg's* tip" -> "off the
peg's tip")."""


def _left_by(verb: str, after: list[str]) -> list[str]:
    """The preposition that says where ``verb`` takes a thing, for the words ``after`` it."""
    if _GOAL_OF_MOTION[verb] == ["out", "of"] and _SUPPORTS.intersection(after[:3]):
        return ["off"]
    return _GOAL_OF_MOTION[verb]


def _goal_of_motion(words: list[str]) -> list[str]:
    """``words`` with "until it leaves the cabinet" as "out of the cabinet" (see
    :data:`_GOAL_OF_MOTION`); the subject may be "it" or a short noun phrase ("until the plate
    enters ...")."""
    for i, w in enumerate(words):
        if (w == "having" and words[i + 1:i + 2] and words[i + 1] in _GOAL_OF_MOTION
                and words[i + 2:i + 3] and (words[i + 2] == "it" or words[i + 2] in _DETERMINERS)):
            return words[:i] + _left_by(words[i + 1], words[i + 2:]) + words[i + 2:]
        if w not in ("until", "till", "so"):
            continue
        for j in range(i + 2, min(i + 5, len(words) - 1)):
            subject = words[i + 1:j]
            verb = j + 1 if words[j] in _AUXILIARIES and j + 2 < len(words) else j
            if w == "so" and (verb != j or not words[verb].endswith("s")):
                continue  # "so it *exits* the cabinet", not "so the puck is left there"
            if words[verb] in _GOAL_OF_MOTION and (subject == ["it"]
                                                   or subject[0] in _DETERMINERS):
                return words[:i] + _left_by(words[verb], words[verb + 1:]) + words[verb + 1:]
    return words


def _with_place(words: list[str], place: list[str]) -> list[str]:
    """``words`` with a state's ``place``: as the object of their last particle that has none
    ("put the nut on" -> "put the nut on the peg", "take the puck out" -> "... out of the hole");
    gone where they name a place of their own ("set it on the shelf": the table it stands on is
    only where it starts); else at the end ("remove the nut the peg")."""
    if place[-1] in _SURFACES:
        return words
    for i in range(len(words) - 1, -1, -1):
        follows = words[i + 1] if i + 1 < len(words) else None
        if words[i] in _PLACE_PARTICLES and follows not in _DETERMINERS and follows != "of":
            return words[:i + 1] + (["of"] if words[i] == "out" else []) + place + words[i + 1:]
    pairs = zip(words, words[1:], strict=False)
    if any(w in _GOAL_PREPOSITIONS and n in _DETERMINERS for w, n in pairs) or place[-1] in words:
        return words  # ... or they name the place's thing ("until the peg stands bare")
    return words + place


def _placed_clauses(words: list[str], placed: list[str], clause: list[int]) -> list[int]:
    """The clause number of each of ``placed``'s words: ``words`` with a place put in, which is a
    clause of its own (a cue before it does not reach into it: "should be turned to locked *the
    unlocked position*")."""
    at = next((i for i, (a, b) in enumerate(zip(words, placed, strict=False)) if a != b),
              len(words))
    return clause[:at] + [max(clause, default=0) + 1] * (len(placed) - len(words)) + clause[at:]


def _head(phrase: list[str]) -> str:
    """A noun phrase's head: its last word before a preposition ("a square *nut* with a handle")."""
    return next((phrase[i - 1] for i, w in enumerate(phrase) if i and w in _PREPOSITIONS),
                phrase[-1])


def _clauses(text: str) -> list[list[str]]:
    """The words of each clause of ``text``, empty clauses left out; a subordinate clause's "and"
    before a thing and a copula begins a clause under the same subordinator ("*since* I want to
    rinse my hands *and the tap is* off" -> "since I want ...", "since the tap is off"), and so
    does one after a state clause ("the window is shut *and the room is* hot")."""
    out = []
    for words in (_WORD.findall(part) for part in _CLAUSE_BREAK.split(text)):
        while words and words[0] in _SUBORDINATORS and (at := _second_subject(words)):
            out.append(words[:at])
            words = [words[0]] + words[at + 1:]
        while (at := _second_subject(words)) and _joins_a_remark(words[:at], words[at + 1:]):
            out.append(words[:at])  # "the window is shut *and the room is* hot"
            words = words[at + 1:]
        if words:
            out.append(words)
    return out


def _joins_a_remark(state: list[str], remark: list[str]) -> bool:
    """Whether ``state`` is a state clause of no place and ``remark`` a thing's short description
    ("the window is shut *and the room is hot*"), which names nothing "it" could refer to; not
    "the box is open and *its lid is lying off to the side*", nor "the puck is *on the table* and
    ...": a place may be where the rest goes."""
    clause = _state_clause(state)
    copula = next((i for i, w in enumerate(remark) if w in _COPULAS), len(remark))
    return clause is not None and not clause.place and len(remark) - copula <= 2 and not (
        set(remark) & _PREPOSITIONS)


def _second_subject(words: list[str]) -> int:
    """Where "and" begins a second subject and copula in ``words`` (0 for none)."""
    for i, w in enumerate(words):
        if w == "and" and words[i + 1:i + 2] and words[i + 1] in _DETERMINERS and any(
                x in _COPULAS for x in words[i + 2:i + 6]):
            return i
    return 0


def goal_phrasing(text: str) -> str:
    """``text`` less the start state it names (see the module doc); unchanged where it names
    none, or where nothing but a state description would be left."""
    if len(_TELEGRAM_STOP.findall(text)) >= 2:
        text = _TELEGRAM_STOP.sub(".", text)
    if (riddle := _RIDDLE.match(text.lower())) is not None:
        text = text.lower()[riddle.end():]
        for said, meant in _SPOKEN_BY:
            text = said.sub(meant, text)
    if (repaired := _repaired(text.lower())) is not None:
        return repaired
    lower = text.lower()
    said = _clauses(lower)
    lines = _POEM_LINE.split(lower)
    if poem := len(lines) >= 3 and not re.search(r"[:=]", text):
        lower = " / ".join([_SCENE_STATE.sub("", lines[0]), *lines[1:]])
    rewritten = _CLOCKWISE.sub("clockwise", _SPELLINGS.sub("counter-clockwise", lower))
    rewritten = _WALL_FREE.sub("", _WALL.sub(r"wall\1", rewritten))
    rewritten = _ITS_STATE.sub("it's", rewritten)
    rewritten = _STOP_WHEN.sub("until", _NEGATED_PLACE.sub(_opposite_place, _not_left(rewritten)))
    rewritten = _ABSENT_FIELD.sub("", rewritten)
    for idiom, goal in _GOAL_IDIOMS + _CLOCK_WAYS + _LOOKS:
        rewritten = idiom.sub(goal, rewritten)
    rewritten = _less_start_of_change(_NEGATED_WISH.sub(_opposite_wish, _NEGATED_STATE.sub(
        _opposite_state, rewritten)))
    clauses, dropped, corrected, stand_in = [], False, False, None
    refused = False  # whether the clause before was all a negated action ("don't turn it ...")
    for asked in map(_goal_of_motion, _clauses(rewritten)):
        words = _less_negations(asked)
        if refused and len(words) > 1 and _is_reason(words):
            words = []  # "don't turn it anticlockwise, *that undoes it*": why not
        refused = bool(asked) and not words
        if dropped and len(words) > 1 and words[0] in _CONJUNCTIONS | {"but", "except"}:
            words = words[1:]  # "there's nothing in the way, *so* push it"
        compared = _COMPARISON.match(" ".join(words))
        continues = corrected and bool(words) and _is_gerund(words[0])
        corrected = bool(words) and _is_correction(words) or continues
        dropped = not words or corrected or bool(compared)
        if not dropped:
            clauses.append(words)
        elif stand_in is None and (not compared or _acts_on(compared, words)):
            stand_in = _object_of(words)  # "you pulled *the drawer* out: push it in"
    kept, subject, places = [], stand_in, []  # places: one per state clause dropped
    scene = False  # whether the clause before says how things are
    for n, words in enumerate(clauses):
        labelled = n > 0 and " ".join(clauses[n - 1]) in _GOAL_LABELS  # "end result: the ..."
        labelled = labelled or poem and n == len(clauses) - 1  # "... / *the chill is shut out*"
        state = None if labelled else _state_clause(words)
        rest = sum(clauses[n + 1:], [])
        if state is None and not labelled and _is_noted_state(words, rest):
            if "it" in rest or words[0] in rest:
                state = _StateClause(["the", words[0]], [], False)  # "door shut, swing it open"
            else:
                words = words[:1]  # "WINDOW SHUT. PUSH OPEN.": the thing stays, its state goes
        if state is None and words[0] in _HOLDING_NOW and _is_state_predicate(words):
            state = _StateClause([], [], False)  # "a lever jutting out, *currently raised*"
        if state is None and scene and _is_state_predicate(words) and words[0] not in STATE_WORDS:
            state = _StateClause([], [], False)  # "a drawer is sticking out, *pulled open*"
        scene = state is not None or words[0] in ("there's", "there") or (
            _is_noun_phrase(words) and n + 2 < len(clauses) and clauses[n + 2][0] in _MODALS)
        if state is None and (described := _less_state_conjuncts(words)) is not None:
            words, subject = described
        modal_next = n + 1 < len(clauses) and clauses[n + 1][0] in _MODALS
        if state is None or state.needs_it and not modal_next and "it" not in rest and (
                not state.subject or _head(state.subject) not in rest):
            if places and not kept and words[0] in _CONJUNCTIONS and len(words) > 1:
                words = words[1:]
            kept.append(words)
        else:
            subject = state.subject or subject
            places.append(state.place)
            if modal_next and state.subject:  # "the lock is unlocked *and should* end locked"
                clauses[n + 1] = state.subject + clauses[n + 1]
    kept = [_drop_state_modifiers(words, subject) for words in kept]
    out = [w for words in kept for w in words]
    if all(w in _FUNCTION_WORDS for w in out):
        return text  # nothing of what it asks would be left
    clause = [n for n, words in enumerate(kept) for _ in words]
    for place in places:
        if place:
            placed = _with_place(out, place)
            clause = _placed_clauses(out, placed, clause)
            out = placed
    out = _less_uncued_opposite(out, clause)
    if out == [w for words in said for w in words]:
        return text
    return " ".join(out)
