# --- man pages (scdoc) -----------------------------------------------------------
# pendulum(1) is written in scdoc; pendulum-scenario(5) is generated from the
# scenario key table by the built program itself (`pendulum scenario --man`),
# so its keys, defaults, units and ranges are the parser's own.
scdoc = find_program('scdoc', native: true)
man_pendulum_scd = configure_file(input: 'pendulum.1.scd.in', output: 'pendulum.1.scd',
  configuration: {'VERSION': meson.project_version(), 'DATADIR': pd_datadir})
man_pendulum = custom_target('pendulum.1',
  input: man_pendulum_scd, output: 'pendulum.1',
  command: [scdoc], feed: true, capture: true,
  install: true, install_dir: get_option('mandir') / 'man1')
man_scenario_scd = custom_target('pendulum-scenario.5.scd',
  output: 'pendulum-scenario.5.scd',
  command: [pendulum_exe, 'scenario', '--man'], capture: true,
  depends: pendulum_module)   # the launcher runs `scenario` from the module
man_scenario = custom_target('pendulum-scenario.5',
  input: man_scenario_scd, output: 'pendulum-scenario.5',
  command: [scdoc], feed: true, capture: true,
  install: true, install_dir: get_option('mandir') / 'man5')
