# The master: one pod at a time (Recreate: two masters on one PVC would write one run). A
# restarted pod continues the run from its checkpoint (--resume-if-present); SIGTERM makes it
# checkpoint and exit 0, and the pod restarts (restartPolicy Always). Once the run is done it only
# reports "done" again: scale both Deployments to 0 (README "Kubernetes"). Its endpoint is
# CURVE-encrypted: it waits for the Secrets longjump-curve-master (its secret.key) and
# longjump-curve-authorized (the worker public keys it lets in) that curve-secrets.sh makes. It
# logs one JSON object per line (--log-format json) for a cluster's log collector, and serves
# Prometheus metrics on port 9555 (--metrics), found by the prometheus.io/* annotations of its pod.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: longjump-results
spec:
  accessModes: [ReadWriteOnce]
  resources:
    requests:
      storage: 1Gi
---
apiVersion: v1
kind: Service
metadata:
  name: longjump-master
spec:
  selector:
    app.kubernetes.io/name: longjump
    app.kubernetes.io/component: master
  ports:
    - name: zmq
      port: 5555
      targetPort: zmq
    # For `kubectl port-forward service/longjump-master 9555` and a ServiceMonitor; an annotated
    # pod is scraped directly (below).
    - name: metrics
      port: 9555
      targetPort: metrics
---
apiVersion: apps/v1
kind: Deployment
metadata:
  name: longjump-master
spec:
  replicas: 1
  strategy:
    type: Recreate
  selector:
    matchLabels:
      app.kubernetes.io/name: longjump
      app.kubernetes.io/component: master
  template:
    metadata:
      labels:
        app.kubernetes.io/name: longjump
        app.kubernetes.io/component: master
      # The convention of Prometheus's example Kubernetes config (prometheus/prometheus,
      # documentation/examples/prometheus-kubernetes.yml, job kubernetes-pods). On the pod only:
      # the same annotations on the Service would have its endpoints scraped a second time.
      annotations:
        prometheus.io/scrape: "true"
        prometheus.io/port: "9555"
        prometheus.io/path: /metrics
    spec:
      terminationGracePeriodSeconds: 60  # the checkpoint takes well under a second
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        seccompProfile: {type: RuntimeDefault}  # Pod Security "restricted"
        fsGroup: 10001  # the PVC writable by the image's user
      containers:
        - name: master
          image: longjump
          # A locally loaded or pushed image is used as it is: with the tag `latest` the default
          # would pull it from Docker Hub, where there is none.
          imagePullPolicy: IfNotPresent
          # Results in /data/results/<preset>-seed<S> (the image's working directory is /data).
          args:
            - longjump-master
            - --preset=quick
            - --resume-if-present
            - --local-workers=0
            - --bind=tcp://0.0.0.0:5555
            - --curve-secret-key=/etc/longjump/curve/master/secret.key
            - --curve-authorized=/etc/longjump/curve/authorized
            - --metrics=0.0.0.0:9555
            - --log-format=json
          ports:
            - name: zmq
              containerPort: 5555
            - name: metrics
              containerPort: 9555
          resources:
            requests: {cpu: 250m, memory: 256Mi}
            limits: {memory: 1Gi}
          # Ready: it accepts connections and can write its results (docker/healthcheck.sh).
          readinessProbe:
            exec:
              command: [/usr/local/bin/longjump-healthcheck]
            periodSeconds: 10
            timeoutSeconds: 10  # its TCP and HTTP probes wait up to 3 s each
          # Alive: its event loop turns (GET /healthz answers 503 once it has not published for
          # a minute: a stuck master, whose ZeroMQ port would still accept connections). It
          # stays 200 while the finished run re-simulates its report.
          livenessProbe:
            httpGet:
              path: /healthz
              port: metrics
            initialDelaySeconds: 20
            periodSeconds: 30
            timeoutSeconds: 5  # a client that says nothing holds one of the two threads 2 s
            failureThreshold: 3
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities: {drop: [ALL]}
          volumeMounts:
            - {name: results, mountPath: /data}
            - {name: curve-master, mountPath: /etc/longjump/curve/master, readOnly: true}
            # Whole, not by subPath: an updated Secret then reaches the running pod, and the
            # master lets a new worker key in without a restart (README "Security").
            - {name: curve-authorized, mountPath: /etc/longjump/curve/authorized, readOnly: true}
      volumes:
        - name: results
          persistentVolumeClaim:
            claimName: longjump-results
        # Files 0440, group fsGroup: readable by the image's user, by nobody else.
        - name: curve-master
          secret: {secretName: longjump-curve-master, defaultMode: 0440}
        - name: curve-authorized
          secret: {secretName: longjump-curve-authorized, defaultMode: 0440}
