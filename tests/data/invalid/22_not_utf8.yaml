# expect: not-utf8 5:17
netspec: 1
name: bad
rate_hz: 15
description: café
