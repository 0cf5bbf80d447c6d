# expect: unsupported-tag 6:5
netspec: 1
name: bad
rate_hz: 15
neurons:
  - !!python/object/apply:os.system ["echo pwned"]
