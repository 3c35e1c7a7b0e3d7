# Workers: stateless, any number (`kubectl scale deployment/longjump-worker --replicas=N`). A
# worker told to exit by a master that checkpoints exits 0 and is restarted to wait for the next.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: longjump-worker
spec:
  replicas: 2
  selector:
    matchLabels:
      app.kubernetes.io/name: longjump
      app.kubernetes.io/component: worker
  template:
    metadata:
      labels:
        app.kubernetes.io/name: longjump
        app.kubernetes.io/component: worker
    spec:
      terminationGracePeriodSeconds: 60  # SIGTERM: the running evaluation (about 12 s) finishes
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
      containers:
        - name: worker
          image: longjump
          args: [longjump-worker, --connect=tcp://longjump-master:5555, --slots=1]
          resources:
            requests: {cpu: "1", memory: 256Mi}  # one slot: one evaluation thread
            limits: {memory: 1Gi}
          # Ready: its master's port answers. No liveness probe: a worker without a master waits
          # and reconnects by itself, and restarting it would not bring the master back.
          readinessProbe:
            exec:
              command: [/usr/local/bin/longjump-healthcheck]
            periodSeconds: 15
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
          volumeMounts:
            - {name: curve-keys, mountPath: /etc/longjump/curve, readOnly: true}
      volumes:
        - name: curve-keys
          secret:
            secretName: longjump-curve-keys
            optional: true
