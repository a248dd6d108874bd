"""The engines that synthesize and evaluate strategies: ``explicit`` (the reference),
``symbolic`` (value layers on BDDs) and ``search`` (a bounded AND-OR search); ``base`` is the
interface they share."""
