%YAML:1.0
---
format: "ksmc-object-db"
version: 0
objects: []
