# src/: the pendulum program.  A library per folder, each compiled with its
# layer's include view alone (tools/layers, doc/ARCHITECTURE.md).
subdir('model')
subdir('scenario')
subdir('solver')
subdir('data')
subdir('analysis')
subdir('figures')
subdir('pipeline')
subdir('sweep')
subdir('study')
subdir('cli')
