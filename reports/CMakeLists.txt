# Report generation checks (label: unit); the report scripts live beside this file.
