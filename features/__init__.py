"""Feature packages: a model section together with everything the pipeline does with it.

Each holds its own IR, YAML reader, Python DSL builder, validator and phase; the core
(dsl/, compiler/) imports them at one place each (docs/architecture.md)."""
