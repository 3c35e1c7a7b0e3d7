# Workers: stateless, any number (`kubectl scale deployment/longjump-worker --replicas=N`). A
# worker told to exit by a master that checkpoints exits 0 and is restarted to wait for the next.
# All workers share one CURVE key pair, the Secret longjump-curve-worker (its secret.key, and the
# master's public key as server.key), made by curve-secrets.sh.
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
        seccompProfile: {type: RuntimeDefault}  # Pod Security "restricted"
        fsGroup: 10001  # the key files readable by the image's user
      containers:
        - name: worker
          image: longjump
          # A locally loaded or pushed image is used as it is: with the tag `latest` the default
          # would pull it from Docker Hub, where there is none.
          imagePullPolicy: IfNotPresent
          args:
            - longjump-worker
            - --connect=tcp://longjump-master:5555
            - --slots=1
            - --curve-server-key=/etc/longjump/curve/worker/server.key
            - --curve-secret-key=/etc/longjump/curve/worker/secret.key
            - --log-format=json
          resources:
            requests: {cpu: "1", memory: 256Mi}  # one slot: one evaluation thread
            limits: {memory: 1Gi}
          # Ready: its master's port answers. No liveness probe: a worker without a master waits
          # and reconnects by itself, and restarting it would not bring the master back.
          readinessProbe:
            exec:
              command: [/usr/local/bin/longjump-healthcheck]
            periodSeconds: 15
            timeoutSeconds: 10  # its TCP probe waits up to 3 s
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities: {drop: [ALL]}
          volumeMounts:
            - {name: curve-worker, mountPath: /etc/longjump/curve/worker, readOnly: true}
      volumes:
        - name: curve-worker
          secret: {secretName: longjump-curve-worker, defaultMode: 0440}
