"""Context node: encodes strings from /task_description into a latched /task_context.

Subscribes: /task_description (std_msgs/String)
Publishes:  /task_context (lexpol_msgs/TaskContext, transient local)
Parameters: encoder (str, "all-MiniLM-L6-v2": encoder id or local model folder, with "+goal"
            for the goal phrasing and/or "+words" for the sentence-plus-words features;
            several joined by "|" for a joint encoder; lexpol up sets the bundle's),
            tasks (str, "MT10": the tasks a text may resolve to),
            resolution (str, "classifier" or "nearest": how a text picks its task),
            classifier_encoders (str, "auto": encoders whose own classifiers give the task
            classifier second opinions, comma-separated; auto: all-mpnet-base-v2+goal+words for
            MT50);
            all read-only
A bad string (empty, whitespace, too long, not UTF-8) is rejected with a logged error and the
last good context stays published. Strings are checked as they arrive and resolved on a thread
of the node's own, the latest first: one superseded by a newer string before its turn is not
resolved (the next context's log line names it), so a burst of strings settles on the last one
after one resolution.
"""

from lexpol_msgs.msg import TaskContext
from rclpy.node import Node
from std_msgs.msg import String

from lexpol.encoder import DEFAULT_ENCODER, InvalidTaskTextError, TextEncoder, check_task_text
from lexpol.serving import (
    DEFAULT_TASKS,
    RESOLUTIONS,
    ContextResolver,
    LatestOnlyWorker,
    classifier_encoders,
)
from lexpol_nodes.params import declare
from lexpol_nodes.qos import LATCHED, STREAM, TOPIC_CONTEXT, TOPIC_TASK, deserialize_string
from lexpol_nodes.runtime import run_node


class ContextNode(Node):
    def __init__(self) -> None:
        super().__init__("context")
        encoder = declare(self, "encoder", DEFAULT_ENCODER,
                          "frozen text encoder: id or local model folder, +goal for the goal "
                          "phrasing, +words for the sentence-plus-words features, several "
                          "joined by | for a joint encoder (lexpol up sets the bundle's)",
                          read_only=True)
        tasks = declare(self, "tasks", DEFAULT_TASKS,
                        "benchmark or task names a text may resolve to", read_only=True)
        resolution = declare(self, "resolution", "classifier",
                             "how a text picks its task: the classifier over the catalogue's "
                             "training texts, or the nearest training text",
                             choices=RESOLUTIONS, read_only=True)
        also = declare(self, "classifier_encoders", "auto",
                       "encoders whose own classifiers give the task classifier second opinions: "
                       "comma-separated ids, auto for the benchmark's measured choice "
                       "(all-mpnet-base-v2+goal+words for MT50, none otherwise), empty for none",
                       read_only=True)
        self.resolver = ContextResolver(
            TextEncoder(encoder), tasks, resolution,
            classifier_encoders=[TextEncoder(e)
                                 for e in classifier_encoders(tasks, also, encoder)])
        self.revision = 0
        self.pub = self.create_publisher(TaskContext, TOPIC_CONTEXT, LATCHED)
        self.worker = LatestOnlyWorker(self.publish_context, self.on_resolve_error,
                                       name="context-resolver")
        # raw=True: the bytes arrive undecoded, so non-UTF-8 text is rejected here, not crashed on
        self.create_subscription(String, TOPIC_TASK, self.on_text, STREAM, raw=True)
        beside = "".join(f", second opinion from {e.encoder_id}"
                         for e in self.resolver.classified.parts[1:])
        self.get_logger().info(f"ready: encoder {self.resolver.encoder.encoder_id}, "
                               f"resolving to {len(self.resolver.tasks)} tasks{beside}")

    def on_text(self, raw: bytes) -> None:
        try:
            text = check_task_text(deserialize_string(raw))
        except InvalidTaskTextError as e:
            self.get_logger().error(f"rejected task description: {e}; keeping the last context")
            return
        self.worker.submit(text)

    def publish_context(self, text: str, skipped: list[str]) -> None:
        ctx = self.resolver.resolve(text)
        self.revision += 1
        msg = TaskContext(text=ctx.text, encoder_id=self.resolver.encoder.encoder_id,
                          embedding=ctx.embedding.tolist(), resolved_task=ctx.task,
                          similarity=ctx.similarity, revision=self.revision)
        msg.header.stamp = self.get_clock().now().to_msg()
        self.pub.publish(msg)
        read_as = f" read as {ctx.read_as!r}" if ctx.read_as != ctx.text else ""
        superseded = (f"; superseded before resolving: {', '.join(map(repr, skipped))}"
                      if skipped else "")
        self.get_logger().info(f"context {self.revision}: {ctx.text!r}{read_as} -> {ctx.task} "
                               f"(confidence {ctx.confidence:.2f}, similarity "
                               f"{ctx.similarity:.2f}){superseded}")

    def on_resolve_error(self, error: BaseException) -> None:
        self.get_logger().error(f"resolving a task description failed: {error!r}; keeping the "
                                f"last context")

    def destroy_node(self) -> None:
        self.worker.close(timeout=5.0)
        super().destroy_node()


def main(args=None) -> None:
    run_node(ContextNode, args=args)


if __name__ == "__main__":
    main()
