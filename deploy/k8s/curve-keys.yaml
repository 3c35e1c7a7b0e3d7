# Placeholder: the CURVE keys of the master and workers, once the transport is encrypted (the
# security issue). Nothing reads it yet; the pods mount it (optional) at /etc/longjump/curve so
# that filling it in needs no change to them.
apiVersion: v1
kind: Secret
metadata:
  name: longjump-curve-keys
type: Opaque
data: {}
