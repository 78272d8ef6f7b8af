"""The closed loop: after every grasp ... release cycle, observe, measure what the cycle did, decide.

Rooms: `cycles` (a plan cut into cycles), `flat_estimate` (the garment's flat size from what has been
seen), `measures` (what a cycle did, from observations only), `decide` (go on, correct, retry, replan or
stop, under a LoopPolicy). The episode (clasp_cli/episode.py) drives them; nothing here reads simulator
state, so the same loop can run on a real robot.
"""
