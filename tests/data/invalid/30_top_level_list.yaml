# expect: wrong-type 2:1
- netspec: 1
- name: bad
