"""The paper's whole system on real IMU recordings (the Awinda laps): sessions -> lead/trail crossing pairs and
level strides (:mod:`.sessions`), the sound foot's height by strapdown integration with zero-velocity updates
(:mod:`.foot`), the network's dataset split by subject (:mod:`.dataset`) and the held-out experiments
(:mod:`.experiments`). docs/awinda.md describes the method and what it measured."""
