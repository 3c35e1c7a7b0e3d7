# The master: one pod at a time (Recreate: two masters on one PVC would write one run). A
# restarted pod continues the run from its checkpoint (--resume-if-present); SIGTERM makes it
# checkpoint and exit 0, and the pod restarts (restartPolicy Always). Once the run is done it only
# reports "done" again: scale both Deployments to 0 (README "Kubernetes").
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
    spec:
      terminationGracePeriodSeconds: 60  # the checkpoint takes well under a second
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001  # the PVC writable by the image's user
      containers:
        - name: master
          image: longjump
          # Results in /data/results/<preset>-seed<S> (the image's working directory is /data).
          args:
            - longjump-master
            - --preset=quick
            - --resume-if-present
            - --local-workers=0
            - --bind=tcp://0.0.0.0:5555
          ports:
            - name: zmq
              containerPort: 5555
          resources:
            requests: {cpu: 250m, memory: 256Mi}
            limits: {memory: 1Gi}
          # Ready: it accepts connections and can write its results (docker/healthcheck.sh).
          readinessProbe:
            exec:
              command: [/usr/local/bin/longjump-healthcheck]
            periodSeconds: 10
          livenessProbe:
            tcpSocket:
              port: zmq
            initialDelaySeconds: 20
            periodSeconds: 30
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
          volumeMounts:
            - {name: results, mountPath: /data}
            - {name: curve-keys, mountPath: /etc/longjump/curve, readOnly: true}
      volumes:
        - name: results
          persistentVolumeClaim:
            claimName: longjump-results
        - name: curve-keys
          secret:
            secretName: longjump-curve-keys
            optional: true
