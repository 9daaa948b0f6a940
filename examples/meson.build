# Example programs: each composes the public API only.
executable('adem-settle', 'settle/settle.c', link_with : adem_lib.get_shared_lib(),
  include_directories : pub_inc, dependencies : [m_dep], install : true)
