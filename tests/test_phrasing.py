"""The goal phrasing: what a task text asks for, less the start state it names."""

import pytest

from lexpol.phrasing import goal_phrasing, is_state_word


@pytest.mark.parametrize(("text", "goal"), [
    # a clause that only describes the state goes; its subject stands in for "it"
    ("the door is shut: swing it open", "swing the door open"),
    ("The drawer is out, shove it home.", "shove the drawer home"),
    ("the drawer's open; close it", "close the drawer"),
    ("the window is already wide open, then slide it closed", "slide the window closed"),
    ("water's off: open the faucet", "open the faucet"),     # a subject of one word
    ("drawer's open, shut it", "shut the drawer"),
    # a state word on the object the verb acts on goes
    ("open the shut door", "open the door"),
    ("Close the pulled-out drawer.", "close the drawer"),
    ("get the closed door open", "get the door open"),
    ("close the drawer that is open", "close the drawer"),
    ("Slide the window that's shut along its track until it's open.",
     "slide the window along its track until it's open"),
    ("lock the door lock which is turned to unlocked", "lock the door lock"),
    ("The plate that's in the cabinet, slide it out sideways.",
     "slide the plate out of the cabinet sideways"),
    ("the drawer is all the way out, push it in", "push the drawer in"),
    ("the drawer is flush and shut; tug it toward you", "tug the drawer toward you"),
    ("shove the half-open drawer shut", "shove the drawer shut"),
    # an absolute or subordinate clause that describes the state goes the same way
    ("with the drawer pulled out, close it", "close the drawer"),
    ("once the door is shut, open it", "open the door"),
    ("now that the window is open, slide it shut", "slide the window shut"),
    # a state that holds for a place: the state goes, the place stays (it often names the task)
    ("the nut is off the peg: put it on", "put the nut on the peg"),
    # ... as the object of the particle that lacks one; with none, it was only where it starts
    ("the plate is in the cabinet: slide it out", "slide the plate out of the cabinet"),
    ("with the nut on the peg, lift it off", "lift the nut off the peg"),
    ("the peg is in the hole: pull it out sideways", "pull the peg out of the hole sideways"),
    ("the block is on the table: set it on the shelf", "set the block on the shelf"),
    ("the nut is fitted over the peg; take it off", "take the nut off the peg"),
    # a posture or a participle before the state belongs to the state, a conjunction to the clause
    ("with the nut resting on the peg, pull it off", "pull the nut off the peg"),
    ("with the lid screwed on the jar, lift it off", "lift the lid off the jar"),
    ("with the drawer hanging out, close it", "close the drawer"),
    ("the door is shut, so open it", "open the door"),
    # a state joined to a description by "and": the state goes, the description stays
    ("the lever handle is raised and facing me: press it down",
     "the lever handle is facing me press the lever handle down"),
    ("the handle is pulled up and points at you; lower it",
     "the handle points at you lower the handle"),
    # when the state holds is a degree; the subject of a possessive is the copula's
    ("the drawer is open at the moment: shut it", "shut the drawer"),
    ("right now the tap's handle is on; turn it off", "turn the tap's handle off"),
    # a place joined to a state by "and" goes with it
    ("the handle is mounted on the side and up; press it down", "press the handle down the side"),
    # "starts" says the start state as "is" does
    ("The drawer starts pulled out; push it in.", "push the drawer in"),
    # a negated state is its opposite; a state joined to another by "but" is a state too
    ("the door is shut but not locked: lock it", "lock the door"),
    ("the door isn't locked yet: lock it", "lock the door"),
    ("turn the tap so the water is no longer on", "turn the tap so the water is off"),
    ("the window won't be open", "the window will be closed"),
    ("The window must not be open; slide it.", "the window must be closed slide it"),
    ("The door shouldn't stay closed; swing it open.", "the door should stay open swing it open"),
    # ... but "not in front" says where a thing is not, not that it is out (set BW)
    ("The button is on the side, not in front; press it from the side.",
     "press the button from the side"),
    ("the plate goes in the side cabinet, not in front of you, so slide it in sideways",
     "the plate goes in the side cabinet slide it in sideways"),
    # ... as does a wish that a state not hold
    ("I don't want that door standing open anymore.", "i want that door standing closed"),
    ("I no longer want the faucet on.", "i want the faucet off"),
    ("we don't need the window open any longer", "we need the window closed"),
    ("No more door hanging wide open, please.", "door hanging wide closed please"),
    ("Enough of the handle sitting down low; pull it up.", "the handle sitting up low pull it up"),
    # a state after a clause's own verb is the goal of it, not a state clause
    ("The lock should be turned so the door is no longer locked.",
     "the lock should be turned so the door is unlocked"),
    # a change written "A -> B" or "from A to B": A's state words go, its thing stays
    ("Door (hinged): open -> closed.", "door hinged closed"),
    ("drawer closed -> open", "drawer open"),
    ("slide the window from open to closed", "slide the window to closed"),
    ("Precondition: peg plugged in; postcondition: peg withdrawn sideways.",
     "peg postcondition peg withdrawn sideways"),
    ("Before: drawer open. After: drawer shut.", "drawer after drawer shut"),
    # a goal clause of motion says its place with the catalogue's preposition
    ("tug the plate sideways until it leaves the cabinet",
     "tug the plate sideways out of the cabinet"),
    ("push the peg until the peg enters the hole", "push the peg into the hole"),
    ("draw the plate sideways until it has left the cabinet",
     "draw the plate sideways out of the cabinet"),
    # one spelling for "counter-clockwise": the subword "clockwise" reads as the opposite
    ("Turn the door lock anticlockwise.", "turn the door lock counter-clockwise"),
    ("rotate the tap counter clockwise", "rotate the tap counter-clockwise"),
    # what is said not to be there goes, with the words that lead into it
    ("Press the button from the front; no wall.", "press the button from the front"),
    ("Reach the goal point, no wall present, nothing to grab.", "reach the goal point"),
    ("the puck is on the table with no wall around; lift it and set it at the goal",
     "lift the puck and set the puck at the goal"),
    ("there's nothing in the way, so push the puck to the goal", "push the puck to the goal"),
    ("close the faucet so no water comes out", "close the faucet"),
    ("The mug should end up clear of the machine, no longer under it.",
     "the mug should end up clear of the machine"),
    # ... as does a contrast, up to the next conjunction, and a negated imperative
    ("lift the handle, the one facing you, not from the side",
     "lift the handle the one facing you"),
    ("slide the plate in not forward but sideways", "slide the plate in but sideways"),
    ("lift the block into the hole (dont sweep it)", "lift the block into the hole"),
    ("Do not pick it up; sweep the block into the hole.", "sweep the block into the hole"),
    ("unlatch nothing, just pull the door open", "just pull the door open"),
    # a correction says what was done wrong, not what to do
    ("No, you pulled it out; slide the peg sideways into the hole.",
     "slide the peg sideways into the hole"),
    ("wrong way, that's taking it apart: put the nut on the peg", "put the nut on the peg"),
    ("Last run you opened the drawer. Close the drawer.", "close the drawer"),
    ("it's sticking out, so push the drawer in", "push the drawer in"),
    ("You keep pulling the drawer out. Push it in.", "push the drawer in"),
    ("someone left the drawer hanging out, bump it back in", "bump the drawer back in"),
    # ... and its thing stands in for "it"
    ("Last try you pulled the drawer out. It went the wrong way; push it closed.",
     "push the drawer closed"),
    ("You keep turning the lock clockwise. Turn it the other way.",  # a direction ends the thing
     "turn the lock the other way"),
    # a gerund clause right after a correction goes on with it ("swing" is no gerund)
    ("You keep opening the drawer, leaving it out. Push it in.", "push the drawer in"),
    ("Last try you pushed the door shut. It went the wrong way; swing it open.",
     "swing the door open"),
    # a comparison with another task goes; a compared action's thing stands in for "it"
    ("Like unlocking the door, but the other way: rotate clockwise to lock it.",
     "rotate clockwise to lock the door"),
    ("Same as the stick push, except pull the box toward you.", "pull the box toward you"),
    ("Like a crane game, lift the puck and drop it in the other bin.",
     "lift the puck and drop it in the other bin"),
    ("press the coffee button, neither pulling nor pushing the cup", "press the coffee button"),
    ("press the handle down from the front rather than from the side",
     "press the handle down from the front"),
    # both sides of an opposite pair named, one after a goal cue: the other is the start
    ("lock = unlocked; want = locked", "lock want locked"),
    ("drawer status: shut | target: open", "drawer status target open"),
    ("faucet on for now, wanted off", "faucet for now wanted off"),
    ("The handle sticks up in front of the robot; I want it pushed down.",
     "the handle sticks in front of the robot i want it pushed down"),
    ("now: handle down / goal: handle up", "handle goal handle up"),
    # a cue marks the last state of the pair right after it, in its clause
    ("Expected: open drawer pushed shut. Actual: it stays open.",
     "expected drawer pushed shut"),
    # a bug report's "Actual:" is what went wrong, up to the next label
    ("Expected: door shut. Actual: the arm swung it open.", "expected door shut"),
    ("Expected: lock turned. Actual: lock untouched. Note: front door.",
     "expected lock turned note front door"),
    # when to stop is the goal
    ("Turn the tap counter-clockwise and stop when the water is on.",
     "turn the tap counter-clockwise and until the water is on"),
    # a negated place is the place left
    ("Check that the nut is not on the peg anymore.", "check that the nut is off the peg anymore"),
    # "it" in a state clause that is not the last, or is still so
    ("No, it's still shut; slide the window open.", "slide the window open"),
    ("mind closing that door? its wide open", "mind closing that door"),
    # "and I ..." begins a clause of its own
    ("The water's on and I want it off; turn the handle.", "i want the water off turn the handle"),
    # a goal of motion after "so"
    ("Slide the plate sideways so it exits the cabinet.",
     "slide the plate sideways out of the cabinet"),
    # a posture with a state, as a clause of its own
    ("There's a lever beside the arm, resting down. Lift it.",
     "there's a lever beside the arm lift it"),
    # a state's place comes in before the opposite pair is read: a cue does not reach into it
    ("The lock is in the locked position, and it should end unlocked.",
     "the lock should end unlocked the position"),
    ("The drawer is shut tight; pull it out.", "pull the drawer out"),
    # "is:" labels the start where a goal's label follows
    ("tap is: off | should be: on", "tap should be on"),
    # a place a thing is no longer at is the place it leaves
    ("The cup should end up on the table, no longer beneath the spout.",
     "the cup should end up on the table out from under the spout"),
    # "and should" goes on with a state clause's subject
    ("The drawer is open and should be shut.", "the drawer should be shut"),
    # a field for a thing that is not there goes
    ("TICKET: lid off; ACTION: put the lid on the box; wall: none",
     "ticket lid off action put the lid on the box"),
    # what a thing should not end as
    ("Push the puck over the edge; it shouldn't end up in the hole.",
     "push the puck over the edge"),
    ("the lever shouldn't be down; lift it up", "the lever lift it up"),
    # goals said by how they look, in the catalogue's words
    ("Swing the door around until it meets the frame.", "swing the door around until it is shut"),
    ("Slide the window along until the gap is gone.", "slide the window along until it is shut"),
    ("Lift the nut until it comes free of the peg.", "lift the nut until it comes off the peg"),
    # a note's fields before its goal's are the start
    ("lock: unlocked | goal: locked", "lock goal locked"),
    ("tap = on; want = off", "tap want off"),
    # what a task is not about
    ("This isn't about pushing the mug; pull it out.", "this pull it out"),
    # a time phrase anywhere in a state clause; "it" with a place
    ("When the drawer is shut like it is now, pull it out.", "pull the drawer out"),
    ("Pull the mug back; it's sitting under the spout right now.", "pull the mug back"),
    # a state alone after a clause that says how things are
    ("There's a window in the frame, currently open, with a handle on the pane. Slide it shut.",
     "there's a window in the frame with a handle on the pane slide it shut"),
    ("Since the handle is sitting up high, push it down.", "push the handle down"),
    # "and it's" begins a clause; a spaced dash ends one
    ("A handle juts out of the box and it's raised up. Press it down.",
     "a handle juts out of the box press it down"),
    ("Like a doorbell - press the button in.", "press the button in"),
    # a correction's object is "it", not the place it went; "it" as its subject is the robot
    ("You slid it along the table. Lift it onto the shelf.", "lift it onto the shelf"),
    ("It twisted the tap clockwise. Turn it the other way.", "turn the tap the other way"),
    ("press: {button: front, wall: false}", "press button front"),
    # a parenthesis is a clause (not one inside an arrow); "given" is a subordinator; a state
    # after "then" is where things end
    ("Open the drawer (it's shut right now).", "open the drawer"),
    ("lock: unlocked --(cw)--> locked", "lock clockwise locked"),
    ("GIVEN the door is closed and unlocked; WHEN the lock is rotated clockwise; THEN the door is "
     "locked.", "when the lock is rotated clockwise then the door is locked"),
    # where a change starts, said with a thing ("from its unlocked position ... to ...")
    ("Rotate the lock from its unlocked position clockwise to the locked position.",
     "rotate the lock from its position clockwise to the locked position"),
    ("twist the tap ccw", "twist the tap counter-clockwise"),
    ("lock: cw", "lock clockwise"),
    # a state clause opened by what the speaker sees, or by "starting" with no subject
    ("Hmm, I notice the drawer is already open; push it shut.", "hmm push the drawer shut"),
    ("Looks like the faucet is still on. Turn it off.", "turn the faucet off"),
    ("Starting out fully shut, pull the window open.", "pull the window open"),
    ("Starting in the cabinet, slide the plate out sideways.",
     "slide the plate out of the cabinet sideways"),
    # why a refused action is wrong goes with it
    ("Don't push the drawer out, that opens it; push it in.", "push it in"),
    # a direction by a clock; a goal said by how it looks; a field set again
    ("Turn the tap the same way as a clock's hands.", "turn the tap clockwise"),
    ("rotate the lock the opposite way to the clock", "rotate the lock counter-clockwise"),
    ("The window should end up ajar.", "the window should end up open"),
    ("Push the pane until it's flush against its frame.", "push the pane until it's shut"),
    ("Right now the handle sits at the top of its travel; press it down.",
     "press the handle down"),
    ("door: open; swing; door: shut", "door swing door shut"),
    # a hyphenated state after a telegraphic verb; "having left" as a goal of motion
    ("close pulled-out drawer", "close drawer"),
    ("Slide the plate sideways, having left the cabinet.",
     "slide the plate sideways out of the cabinet"),
    # a clock's way said with "the way", "against" or "opposite to"; a state after a thing alone
    # before a modal; an inverted conditional; a verb of perception's object in a state
    ("Turn the valve against the way a clock turns.", "turn the valve counter-clockwise"),
    ("Twist the knob in the direction a clock's hands move.", "twist the knob clockwise"),
    ("The drawer, still shut, should be pulled open.", "the drawer should be pulled open"),
    ("Should the door be locked, turn its lock counter-clockwise.",
     "turn its lock counter-clockwise"),
    ("When you notice the lever lowered, raise it.", "raise the lever"),
    # an earlier try's account is a correction; the robot and its parts never stand in for "it"
    ("The earlier attempt pushed the drawer out; push it back in.", "push the drawer back in"),
    ("Last time the lever only went halfway up; raise it all the way.",
     "raise the lever all the way"),
    ("Last attempt the gripper missed the mug; pull it out from under the machine.",
     "pull the mug out from under the machine"),
    ("Last try you only turned the dial a quarter. Spin it a half turn.",
     "spin the dial a half turn"),
    # a state with where the thing stands; a second state clause after "and"; a place the rest
    # names already is not put in again
    ("The window is wide open in front of you; slide it shut.", "slide the window shut"),
    ("The door is closed and its lock is set to unlocked. Turn the lock clockwise.",
     "turn the lock clockwise"),
    ("The nut is fitted onto the peg; lift it until the peg is bare.",
     "lift the nut until the peg is bare"),
    # a subordinate clause's second subject; "at the bottom" after a state; a thing named again
    # in the rest stands for "it"; a surface is where a thing starts
    ("Because I need water and the tap is off, turn it on.",
     "because i need water turn the tap on"),
    ("The lever is down at the bottom; raise it.", "raise the lever"),
    ("A ring with a handle is resting around a post on the table; lift the ring off the post.",
     "lift the ring off the post"),
    ("The plate is on the table: slide it in.", "slide the plate in"),
    # "please" ends a clause before "it's"; "its" before a state and "and"; "and it is" begins a
    # clause; a time phrase in a state clause (sets BL and BM)
    ("close the door pls its wide open", "close the door"),
    ("close the door, it is wide open and it is freezing", "close the door it is freezing"),
    ("Honestly, the window remains shut after all this time. Slide it across so it opens.",
     "honestly slide the window across so the window opens"),
    # what is wrong, then a request to put it right: the state's opposite, or what it says should
    # be instead; a thing left or found in a state is a state clause (set BQ)
    ("the drawer is pulled out and left open - fix that",
     "the drawer is pushed in and left closed"),
    ("The tap is running, please sort it out.", "the tap is off"),
    ("the window's open, can you deal with that?", "the window's closed"),
    ("The door lock is set to unlocked. Fix it.", "the door lock is set to locked"),
    ("the handle is in the raised position; fix that", "the handle is in the lowered position"),
    ("the nut sits around the peg, make it right", "the nut sits off the peg"),
    ("the mug is out in front of the machine, not under the spout -- fix that",
     "the mug should be under the spout"),
    ("The puck is on the table and the shelf above is empty — fix that.",
     "the puck is on the table and the shelf above is empty"),   # another thing's state: as said
    ("Drawer found shut; pull it out.", "pull the drawer out"),
    ("BREAKING: window left open overnight, slide it shut", "breaking slide the window shut"),
    ("news: the door found swinging open, shut it", "news shut the door"),
    # a repair after "has been left", with ", please", after a sentence of its own, or with what
    # should be instead (sets BR and BS)
    ("The tap has been left running. Sort it out.", "the tap has been left off"),
    ("The window is sticking out, open. Fix this, please.", "the window is sticking in, closed"),
    ("The lights are on, but the drawer is still open. Correct it.", "the drawer is still closed"),
    ("The plate is in the cabinet when it should be out to the side -- make it right.",
     "the plate should be out to the side"),
    ("The nut is on the table when it belongs on the peg. Fix it.",
     "the nut should be on the peg"),
    ("The door has been left open; please shut it.", "please shut the door"),  # a state clause
    # a clause break at " / ", a state "currently" holds, one joined by "and" to a short remark,
    # a participle not in -ed, "flat in its frame" (sets BX-CA)
    ("The drawer is out / push it back in.", "push the drawer back in"),
    ("Currently the door is shut; swing it open.", "swing the door open"),
    ("The window is shut and the room is hot; slide it open.",
     "the room is hot slide the window open"),
    ("the box is open and the lid is off; put the lid on the box", "put the lid on the box"),
    ("The box is open and its lid is lying next to it. Cap the box.",  # a thing "it" may be
     "The box is open and its lid is lying next to it. Cap the box."),
    ("The window is slid shut; push it open.", "push the window open"),
    ("The door is shut flat in its frame; open it.", "open the door"),
    # an order not to leave a thing in a state is that state's clause (set BX)
    ("Don't leave the side-mounted handle down, pull it up.", "pull the side-mounted handle up"),
    ("Don't leave the drawer hanging open, slide it shut.", "slide the drawer shut"),
    ("Don't leave the cup under the coffee machine, slide it back out toward you.",
     "slide the cup back out of the coffee machine toward you"),
    # a telegram's STOP, a note's state without a copula by its opposite, a state tucked away or
    # flush against a thing (sets BV and BW)
    ("DOOR SHUT STOP SWING IT OPEN STOP", "swing the door open"),
    ("tap off, turn it on", "turn the tap on"),
    ("The drawer is shut flush against the cabinet right now. Pull it out so it's standing open.",
     "pull the drawer out so it's standing open"),
    ("The plate is currently tucked away inside the cabinet. Slide it back out.",
     "slide the plate back out of the cabinet"),
    # a note's state with a degree, the thing named again or a short order after it; a clock's
    # way in older English; a degree before an attributive state; "been" in a relative clause; a
    # state and when it held; "inside" alone; a goal's label "when done"; a rare word for a wall
    # (sets BW-CE)
    ("Status: door wide open -- swing that door closed.", "status swing that door closed"),
    ("drawer open, we push, drawer shut", "we push drawer shut"),
    ("WINDOW SHUT STOP PUSH OPEN STOP", "window push open"),  # the thing stays, its state goes
    ("Turn the lock against the clock's course.", "turn the lock counter-clockwise"),
    ("Turn the tap as the clock hand goeth.", "turn the tap clockwise"),
    ("spin the dial widdershins", "spin the dial counter-clockwise"),
    ("twist the knob sunwise", "twist the knob clockwise"),
    ("open the presently shut door", "open the door"),
    ("Open the door that's been shut.", "open the door"),
    ("The drawer was open when I came in; push it shut.", "push the drawer shut"),
    ("The plate's inside; slide it out.", "slide the plate out"),
    ("When done, the handle sits at the bottom.", "when done the handle sits down"),
    ("Reach round the bulkhead to the goal.", "reach round the wall to the goal"),
    ("WINDOW WIDE OPEN IN ITS FRAME! GET IT SHUT.", "get the window shut"),
    ("push the block over the wall-free table", "push the block over the table"),
    # a riddle the thing speaks before its answer; a thing that slips or slides clear of
    # another, or comes off a support it leaves; "forth from" (sets BV-CD)
    ("I'm glass in a frame and shut tight; what am I? A window. Push me open.",
     "a window. push it open."),
    ("I'm a stick on a pivot, lying flat; what am I? A lever. Pull me up.",
     "a lever. pull it up."),
    ("Draw the nut upward until it slips free of the top.",
     "draw the nut upward until it slips off the top"),
    ("Push the plate so it slides backward clear of the cabinet.",
     "push the plate so it slides backward off the cabinet"),
    ("Grip the nut and raise it until it leaves the peg's tip.",
     "grip the nut and raise it off the peg's tip"),
    ("Slide the plate until it leaves the cabinet sideways.",  # no support: out of it
     "slide the plate out of the cabinet sideways"),
    ("Bring the platter forth from the cupboard, sidelong.",
     "bring the platter out of the cupboard sidelong"),
    ("Draw the cup forth from beneath the machine.", "draw the cup out from beneath the machine"),
    # a clause of a state alone that holds "currently" is the start's (set CG)
    ("The rig has a lever jutting out from its flank, currently raised. Shove it down.",
     "the rig has a lever jutting out from its flank shove it down"),
    ("Observe the lock on this door, presently engaged; turn it counter-clockwise.",
     "observe the lock on this door turn it counter-clockwise"),
    # a poem's first line is the scene and its last the end (set CG)
    ("Locked door in the hall / the latch turned against the clock / the door swings free",
     "door in the hall the latch turned against the clock the door swings free"),
    ("Drawer standing open / a push along its runners / now the drawer is shut",
     "drawer a push along its runners now the drawer is shut"),
    # a quoted start before an arrow loses its state and its copula; what follows the arrow is a
    # clause of its own (set CJ)
    ('Re: "the window is shut" -> push it open.', "re the window push it open"),
    ('Re: "the drawer is still sticking out" -> shove it back in.',
     "re the drawer shove it back in"),
    ("the door is hanging open -> swing it shut", "the door swing it shut"),
    ("coffee machine: button not pressed -> pressed", "coffee machine button pressed"),
    # a subject that is a clause is no thing's: its "it" stays (it was the clause, twice)
    ("The arm shall cause the door to swing until it stands ajar and passable.",
     "the arm shall cause the door to swing until it stands open and passable"),
])
def test_the_start_state_is_dropped(text, goal):
    assert goal_phrasing(text) == goal


@pytest.mark.parametrize("text", [
    "Rotate the handle until it reaches the open position.",  # a state reached is the goal
    "Ticket: the window won't open.",  # a complaint: what it should do
    "Drawer out. Now: push it in.",  # "now:" with no goal's label after it
    "Take the nut and you put it on the peg.",
    "Move the puck from the table to the shelf.",  # a place it starts at, no state
    "The wall shouldn't stop you; go around it to the goal.",  # not what it ends as
    "Leave the mug here, it isn't under the spout yet; push it under.",  # the negation rule's
    "Open the drawer.",                                # nothing to drop: unchanged to the character
    "turn the lock to the locked position",            # after a preposition it is the goal
    "the button is behind a wall: press it from above",  # where a thing is names the task
    "the door is shut",                                # nothing would be left
    "I don't want the puck in the bin",                # nothing it asks for would be left
    # a negated wish with no state to turn says where things are, which names them
    "I don't want the mug left under the coffee machine anymore; pull it out.",
    "raise that side-mounted handle",                  # a compound's place part names the task
    "pick up the ring-shaped nut",
    "The arm ought to twist the door latch clockwise until it is locked, okay?",
    "End result: the handle is pressed all the way down.",   # a labelled goal, not a start state
    "Turn the lock until it clicks and the door is locked.",  # "and" after a goal, not a state
    "Don't leave the door open.",                      # nothing but the state would be left
    "the handle points sideways and is down; pull it up",           # not a subject and a state
    "the nut is on the peg and loose; take it off",                 # a place, then no state
    "push the red block to the goal",
    "leave the faucet on",
    "pick up the puck",
    "close that drawer all the way",
    "with the wall in the way, press the button downward",   # "in the way" is where, not a state
    "the wall is in the way: press the front button anyway",
    "with the stick in the gripper, pull the container",     # no "it" refers back: a tool, kept
    "the puck is in the bin",
    "Rotate the faucet counter-clockwise.",            # the catalogue's spelling already
    "push the puck until it reaches the goal",         # not a verb of leaving or entering
    "let's open the door",
    "push the door until it is shut",                  # a copula later is not a state clause
    "that's open: close it",                           # a pronoun names no thing to stand in
    "pick up the puck that's on the table",            # a relative that says where, not how
    "Drawer out, now.",                                # a clause of a time phrase only
    "press it from above, just now",
    "Please reach the goal, but don't hit the wall.",     # a negated contact: the wall is there
    "Without bumping the barrier, carry the puck to the goal.",
    "push the puck to the goal without lifting it",    # "without" a verb says how
    "No, the other way.",                              # a correction only: nothing would be left
    "Last try you bumped the wall. Go around it to the goal.",  # a wrong contact: the wall is there
    # both sides of an opposite pair, neither or both after a goal cue; a particle before a
    # determiner is a preposition; "end up" names no state
    "pick up the nut and put it down on the peg",
    "Lift the puck off the table and set it on the target.",
    "The handle should end up pushed all the way down.",
    "I want the top button pressed down, even though a wall stands in the way of it.",
    "lift the handle up to the top of its travel",     # where it goes, not where it is
    "Push the puck until it clears the wall.",         # clearing a wall is going past it
    "race against the clock and open the drawer",      # no way of turning
    "the front-facing button, pressed",                # a state after a thing alone: the goal
    "Should the handle be pressed down?",              # a question with nothing after it
    "The button is pressed in behind the wall; press it again.",  # "behind a wall" names a task
    "press the button at the top",                     # no state before "at the top"
    "fix it",                                          # nothing said wrong: no state to turn
    "the button hasn't been pressed, fix that",        # nothing to turn
    "turn the knob left until it's unlocked",          # "left" as a direction, not a state's
    "push the block left of the goal",
    "The puck sits by the hole; it should have been pushed in. Fix that.",  # it says what it wants
    "The drawer is way out. Push it in and fix that.",  # it asks for something before the repair
    "Turn the lock so it clicks and the door is locked.",  # a second subject outside a
    # subordinate clause is where things end
    "Faucet off - twist it clockwise.",                # a note without its opposite: the goal
    "drawer open",                                     # an order, not a note
    "What am I doing wrong? Open the drawer.",         # no riddle: "what am I" asks no answer
    # a navigator's arrival labels the goal: its state clause stays (set CG)
    "Approach the door. Turn the lock clockwise. You have arrived: the door is locked.",
    "Open the window wide / let the breeze come in / slide it on its rail",  # a verb's state
    "Shut it tight, the drawer / push along its runners / flush with the desk",
    "PRESS THE BUTTON AND STOP",                       # one STOP: not a telegram
    "The puck is up against the wall, push it to the goal.",  # the wall names the task
    "push the puck, racing against the clock",          # how fast, not which way
])
def test_texts_that_name_no_start_state_come_back_unchanged(text):
    assert goal_phrasing(text) == text


def test_state_words():
    assert all(map(is_state_word, ["open", "closed", "pulled-out", "locked", "off", "flush",
                                   "half-open", "sticking-out"]))
    assert not any(map(is_state_word, ["door", "red", "bed", "press", "side", "side-mounted",
                                       "ring-shaped", "head-on"]))
