# Who may reach the master's pod (README "Kubernetes", "Security"): its ZeroMQ port only from the
# run's workers, its metrics port only from Prometheus (pods labelled app.kubernetes.io/name:
# prometheus, in any namespace; change the selector in an overlay for another scraper). The
# kubelet's probes come from the pod's node, which a NetworkPolicy always lets in. Without it any
# pod of the cluster could hold the metrics server's threads or memory (its HTTP library bounds
# neither a request's header lines nor its whole time) or the ZeroMQ port's connections; CURVE
# keeps strangers out of the run, not off the port. Takes effect where the network plugin enforces
# NetworkPolicy (most do; kubenet does not).
apiVersion: networking.k8s.io/v1
kind: NetworkPolicy
metadata:
  name: longjump-master
spec:
  podSelector:
    matchLabels:
      app.kubernetes.io/name: longjump
      app.kubernetes.io/component: master
  policyTypes: [Ingress]
  ingress:
    - from:
        - podSelector:
            matchLabels:
              app.kubernetes.io/name: longjump
              app.kubernetes.io/component: worker
      ports:
        - {port: zmq, protocol: TCP}
    - from:
        # matchExpressions, not matchLabels: the base's commonLabels would add part-of: longjump
        # to a matchLabels, which Prometheus's pods do not carry.
        - namespaceSelector: {}
          podSelector:
            matchExpressions:
              - {key: app.kubernetes.io/name, operator: In, values: [prometheus]}
      ports:
        - {port: metrics, protocol: TCP}
