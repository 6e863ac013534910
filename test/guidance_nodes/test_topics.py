# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Contract topic names.

Absolute in topics.py, relative in the nodes, resolving to the contract's names.
"""
from __future__ import annotations

from guidance_nodes import topics
import pytest
from rclpy.expand_topic_name import expand_topic_name

NODE_TOPICS = (*topics.INPUT_TOPICS, *topics.OUTPUT_TOPICS, topics.FLOOR_DROPS)


@pytest.mark.parametrize('topic', NODE_TOPICS)
def test_a_relative_name_resolves_to_the_contract_name_in_the_root_namespace(topic):
    name = topics.relative(topic)
    assert topic.startswith('/') and not name.startswith('/')
    assert expand_topic_name(name, 'floor_plane', '/') == topic


@pytest.mark.parametrize('topic', NODE_TOPICS)
def test_a_namespace_moves_a_relative_name(topic):
    assert expand_topic_name(topics.relative(topic), 'floor_plane', '/rig') == '/rig' + topic


def test_the_global_topics_stay_absolute_as_tf2_and_diagnostic_updater_have_them():
    for topic in (topics.TF, topics.TF_STATIC, topics.DIAGNOSTICS):
        assert topic.startswith('/') and topic not in NODE_TOPICS
        assert expand_topic_name(topic, 'floor_plane', '/rig') == topic
