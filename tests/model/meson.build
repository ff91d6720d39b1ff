# --- model, consistent start ----------------------------------------------------
foreach t : ['t1001-model', 't1002-start']
  test(t, executable(t, t + '.c', dependencies: [pd_dep, test_lib_dep]),
       protocol: 'tap', env: test_env, timeout: 120, suite: 'model')
endforeach
