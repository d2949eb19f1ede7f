#version 330

in vec3 v_TEXCOORD0;
layout(location = 0) out vec4 o_COLOR0;

void main()
{
    o_COLOR0 = vec4((v_TEXCOORD0 * 0.5) + vec3(0.5), 1.0);
}

