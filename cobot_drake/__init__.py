"""cobot-drake: anticipatory decision-making for collaborative robots (Görür et al., HRI 2018) on
Drake's systems framework. The command is ``cobot-drake`` (:mod:`cobot_drake.cli`)."""

__version__ = "0.2.0"
