"""Full-solver tests of /SPH/INOUT (issue 4 acceptance): small decks from the validation
case builders, run by the whole cycle.  Bigger ones are marked ``long``."""
