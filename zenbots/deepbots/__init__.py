"""deepbots' module tree on zenbots: a port changes ``from deepbots...`` into
``from zenbots.deepbots...`` (and ``gym`` into ``gymnasium``), nothing else. See
``docs/deepbots.md`` for every element and how it behaves."""
